#!/usr/bin/env bash
# ParaView for real: a short beam run (ANG-FTG at 4 mm to 1 ms, a frame every 0.1 ms) opened
# by ParaView's own XDMF reader in pvbatch (tools/paraview_check.py: the time
# steps, the blocks, the arrays and the last frame's values against the HDF5 file, and two
# renders) under an Xvfb of its own. Fails on any mismatch and on any error ParaView prints.
# Installs Debian's paraview, python3-paraview and xvfb when missing (root).
#
#   tools/paraview-check.sh [OUT_DIR]     (default docs/results/paraview: the README's pictures)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/paraview}
bin=${SHATTER_BINARY:-build/shatter}
if ! command -v pvbatch > /dev/null || ! command -v Xvfb > /dev/null || \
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
# An X server of our own (xvfb-run's readiness handshake lost the race under a loaded suite
# once: "bad X server connection"): the first free display, used once its socket is there.
xpid=""
for d in $(seq 90 130); do
  [ -e "/tmp/.X$d-lock" ] && continue
  Xvfb ":$d" -screen 0 1920x1080x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
  xpid=$!
  for i in $(seq 100); do [ -S "/tmp/.X11-unix/X$d" ] && break; sleep 0.1; done
  if [ -S "/tmp/.X11-unix/X$d" ] && kill -0 "$xpid" 2> /dev/null; then display=":$d"; break; fi
  kill "$xpid" 2> /dev/null || true
  xpid=""
done
[ -n "$xpid" ] || { echo "no X server could be started"; cat "$work/xvfb.log"; exit 1; }
trap 'kill "$xpid" 2> /dev/null || true; rm -rf "$work"' EXIT
sleep 0.5
status=0
DISPLAY=$display pvbatch --force-offscreen-rendering tools/paraview_check.py \
  "$work/beam.xdmf" "$work/beam.h5" "$out" 2> "$work/err.txt" || status=$?
if [ -s "$work/err.txt" ]; then
  echo "ParaView printed on stderr:"
  cat "$work/err.txt"
  status=1
fi
exit $status
