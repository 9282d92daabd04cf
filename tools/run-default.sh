#!/usr/bin/env bash
# The main job: set-up on a fresh Debian 12 machine, Release build, then the laminated glass
# beam ANG-FTG (ANG on the impact side) at a coarse resolution (4 mm everywhere, the first
# millisecond: the impact, the first breaks of both plies and the waves to RF3), a few
# minutes on 2 cores; then its pictures and report. The production runs (0.5 or 1 mm fine
# zone, 5 ms): build/lg-impact all --fine 0.001 --threads 2 (see README, "The beam").
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
out=results/default
./build/lg-impact ANG-FTG --fine 0.004 --end-time 1e-3 --threads "$(nproc)" --out-dir "$out" \
  --set output.frames_every=5e-5 --pictures 1e-4,2.5e-4,5e-4,1e-3
/usr/bin/python3 tools/lg_report.py "$out" --out "$out/report"
echo
echo "result:   $out/ANG-FTG.h5 (ParaView: $out/ANG-FTG.xdmf)"
echo "pictures: $out/ANG-FTG/*.png (summary: $out/ANG-FTG/summary.json, force history: $out/ANG-FTG/force.csv)"
echo "report:   $out/report/ANG-FTG/report.md (table: $out/report/summary.md)"
