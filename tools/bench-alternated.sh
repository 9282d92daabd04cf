#!/bin/bash
# Alternated benchmark rounds: each round runs every given shatter_bench binary once, in turn,
# so that a binary before a change and after it share the machine's state. Run it with nothing
# else of ours running; compare medians over the rounds.
#   tools/bench-alternated.sh ROUNDS FILTER BENCH_BINARY...
#   e.g. tools/bench-alternated.sh 3 'BM_JointedWholeStep|BM_DiscreteCrackLanes/lanes:8|BM_BeamStep' \
#        /tmp/bench-before build/shatter_bench
set -euo pipefail
rounds=$1 filter=$2
shift 2
uptime
for r in $(seq 1 "$rounds"); do
  for b in "$@"; do
    echo "== round $r $b"
    "$b" --benchmark_filter="$filter" --benchmark_min_time=2 2>/dev/null | grep BM_
  done
done
uptime
