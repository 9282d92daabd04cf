#!/usr/bin/env bash
# ParaView for real: a short beam run (ANG-FTG at 4 mm to 1 ms, a frame every 0.1 ms) opened
# by ParaView's own XDMF reader in pvbatch under xvfb-run (tools/paraview_check.py: the time
# steps, the blocks, the arrays and the last frame's values against the HDF5 file, and two
# renders). Fails on any mismatch and on any error ParaView prints. Installs Debian's
# paraview, python3-paraview and xvfb when missing (root).
#
#   tools/paraview-check.sh [OUT_DIR]     (default docs/results/paraview: the README's pictures)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/paraview}
bin=${SHATTER_BINARY:-build/shatter}
if ! command -v pvbatch > /dev/null || ! command -v xvfb-run > /dev/null || \
   ! dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -o DPkg::Lock::Timeout=120 -qq
  apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=120 paraview python3-paraview xvfb xauth
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sets=()
for b in top pvb bottom impactor; do sets+=(--set "bodies.$b.refine.0.size=0.004"); done
for b in top pvb bottom; do sets+=(--set "bodies.$b.mesh_size=0.004"); done
"$bin" run scenes/lg-beam/ANG-FTG.toml "${sets[@]}" --set output.frames_every=1e-4 --end-time 1e-3 \
  -o "$work/beam.h5" --threads 2 --quiet 2> /dev/null
status=0
xvfb-run -a -s "-screen 0 1920x1080x24" pvbatch --force-offscreen-rendering tools/paraview_check.py \
  "$work/beam.xdmf" "$work/beam.h5" "$out" 2> "$work/err.txt" || status=$?
if [ -s "$work/err.txt" ]; then
  echo "ParaView printed on stderr:"
  cat "$work/err.txt"
  status=1
fi
exit $status
