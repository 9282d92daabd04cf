#!/usr/bin/env bash
# The test command: set-up on a fresh Debian 12 machine, Release build, the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure --timeout 600
