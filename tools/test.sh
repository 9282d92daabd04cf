#!/usr/bin/env bash
# The test command: set-up on a fresh Debian 12 machine, Release build, the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure --timeout 600
# A short fuzz run of the scene parser (libFuzzer, clang): 30 s from the committed seed corpus.
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DSHATTER_FUZZ=ON \
  -DSHATTER_BUILD_TESTS=OFF -DSHATTER_BUILD_BENCH=OFF > /dev/null
cmake --build build-fuzz -j2 --target scene_fuzz
work=$(mktemp -d)
cp tests/fuzz/corpus/* "$work"/
./build-fuzz/scene_fuzz "$work" -max_total_time=30 -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 2>&1 | tail -n 5
rm -rf "$work"
