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
# An X server of our own on the first free display, used once a client can open it. Under a
# loaded suite pvbatch twice found "bad X server connection" (once through xvfb-run, once
# with a server whose socket existed); the server's log is printed then, and the check is
# tried again on a fresh server, three times at most.
py=/usr/bin/python3
opens='import ctypes, sys
x = ctypes.CDLL("libX11.so.6")
x.XOpenDisplay.restype = ctypes.c_void_p
x.XOpenDisplay.argtypes = [ctypes.c_char_p]
sys.exit(0 if x.XOpenDisplay(sys.argv[1].encode()) else 1)'
xpid=""
display=""
start_x() {
  display=""
  for d in $(seq 90 130); do
    [ -e "/tmp/.X$d-lock" ] && continue
    Xvfb ":$d" -screen 0 1920x1080x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
    xpid=$!
    for i in $(seq 200); do
      "$py" -c "$opens" ":$d" 2> /dev/null && { display=":$d"; return 0; }
      kill -0 "$xpid" 2> /dev/null || break
      sleep 0.1
    done
    kill "$xpid" 2> /dev/null || true
  done
  echo "no X server could be started"
  cat "$work/xvfb.log"
  return 1
}
trap 'kill "$xpid" 2> /dev/null || true; rm -rf "$work"' EXIT
status=1
for attempt in 1 2 3; do
  start_x || exit 1
  status=0
  DISPLAY=$display pvbatch --force-offscreen-rendering tools/paraview_check.py \
    "$work/beam.xdmf" "$work/beam.h5" "$out" > "$work/out.txt" 2> "$work/err.txt" || status=$?
  kill "$xpid" 2> /dev/null || true
  wait "$xpid" 2> /dev/null || true
  if grep -q "bad X server connection" "$work/err.txt"; then
    echo "attempt $attempt: pvbatch could not connect to $display; the server's log:"
    cat "$work/xvfb.log"
    status=1
    continue
  fi
  break
done
cat "$work/out.txt"
if [ -s "$work/err.txt" ]; then
  echo "ParaView printed on stderr:"
  cat "$work/err.txt"
  status=1
fi
exit $status
