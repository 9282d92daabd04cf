#!/usr/bin/env bash
# The main job: set-up on a fresh Debian 12 machine, Release build, the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/shatter run scenes/examples/default.toml --threads "$(nproc)"
/usr/bin/python3 tools/plot_series.py results/default.h5 results/default.png
