#!/bin/bash
# Alternated rounds of shatter binaries resumed from one checkpoint: each round copies the
# checkpoint and its result afresh for every binary, in turn, and runs it on one thread to
# T_END; it prints each run's wall and user seconds and its own stepping seconds (the log's
# "done: ... steps in S s"), and compares every result with the first binary's, dataset by
# dataset (h5diff, /meta and EXCLUDE paths left out). Stop our other runs meanwhile (kill -STOP,
# then -CONT), or say what ran beside.
#   tools/resume-alternated.sh ROUNDS CHECKPOINT RESULT T_END SCRATCH BINARY... [-- EXCLUDE...]
#   e.g. tools/resume-alternated.sh 3 member-0005.checkpoint.h5 member-0005.h5 0.000625805 /tmp/alt \
#        /tmp/before/shatter build/shatter -- /series/probes/impact/peak /series/probes/impactor_total/peak
set -uo pipefail
rounds=$1 cp=$2 res=$3 tend=$4 scratch=$5
shift 5
bins=() excl=(--exclude-path /meta)
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
for p in "$@"; do excl+=(--exclude-path "$p"); done
uptime
for r in $(seq 1 "$rounds"); do
  for i in "${!bins[@]}"; do
    d=$scratch/round$r-bin$i
    rm -rf "$d" && mkdir -p "$d" && cp "$cp" "$d/cp.h5" && cp "$res" "$d/res.h5"
    /usr/bin/time -o "$d/time.txt" -f "%e %U" "${bins[$i]}" run --resume "$d/cp.h5" -o "$d/res.h5" --end-time "$tend" \
      --threads 1 --quiet > "$d/out.txt" 2>&1
    t=$(cat "$d/time.txt")
    s=$(grep -o "steps in [0-9.]* s" "$d/res.log" | tail -1)
    same=""
    [ "$i" -gt 0 ] && { h5diff "${excl[@]}" "$scratch/round$r-bin0/res.h5" "$d/res.h5" > /dev/null && same="same bits" || same="DIFFERS"; }
    echo "round $r ${bins[$i]}: wall, user $t; $s $same"
  done
done
uptime
