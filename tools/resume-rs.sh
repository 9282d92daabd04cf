#!/bin/bash
# What a resume costs in a scene with a residual stress, before and after resumes stopped
# relaxing again: FTG-FTG-rs at a 2 mm fine zone to 20 us, once straight and once as 10 us
# plus a resume to 20 us. The resume is made from copies of one checkpoint by each binary;
# each resumed result is compared with the straight run outside /meta (h5diff).
#   tools/resume-rs.sh OLD_SHATTER NEW_SHATTER [OUT_DIR]
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2"); out=${3:-/tmp/resume-rs}
scene=$(realpath "$(dirname "$0")/../scenes/lg-beam/FTG-FTG-rs.toml")
sets=()
for b in top pvb bottom impactor; do sets+=(--set "bodies.$b.refine.0.size=0.002"); done
mkdir -p "$out" && cd "$out"
rm -rf straight half old new && mkdir straight half old new
timed() { local label=$1; shift; /usr/bin/time -f "$label %e s" "$@" --threads 1 --quiet 2>&1 | grep -v warning; }
timed "straight (old binary)" "$old" run "$scene" "${sets[@]}" --end-time 2e-5 -o straight/run.h5
timed "first half (old binary)" "$old" run "$scene" "${sets[@]}" --end-time 1e-5 --checkpoint-every 1e-5 -o half/run.h5
for who in old new; do
  cp half/run.h5 half/run.checkpoint.h5 "$who/"
  bin=$old; [ "$who" = new ] && bin=$new
  timed "resume ($who binary)" "$bin" run --resume "$who/run.checkpoint.h5" -o "$who/run.h5" --end-time 2e-5
  if h5diff -q --exclude-path /meta straight/run.h5 "$who/run.h5"; then
    echo "resume ($who binary): every dataset outside /meta equals the straight run's"
  else
    echo "resume ($who binary): differs from the straight run"
  fi
done
