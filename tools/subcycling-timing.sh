#!/bin/bash
# Subcycling's stepping seconds (README "Subcycling"): ANG-FTG and FTG-FTG at 1 mm, their first
# 20 us, without and with time.subcycling = 3, two rounds alternated, our other runs (the
# ensembles' members and the study's lg-impact) paused with SIGSTOP meanwhile.
# Usage: tools/subcycling-timing.sh > docs/results/subcycling-timing.txt
cd "$(dirname "$0")/.."
S1="--set bodies.top.refine.0.size=0.001 --set bodies.pvb.refine.0.size=0.001 --set bodies.bottom.refine.0.size=0.001 --set bodies.impactor.refine.0.size=0.001"
P=$(pgrep -f "results/bin-.*/shatter ensemble|results/convergence.*/frozen-.*/lg-impact" | tr '\n' ' ')
if [ -n "$P" ]; then
  kill -STOP $P
  trap "kill -CONT $P" EXIT
fi
uptime
for r in 1 2; do
  for mk in ANG-FTG FTG-FTG; do
    for th in 1 2; do
      [ $mk = FTG-FTG ] && [ $th = 2 ] && continue
      for L in 0 3; do
        build/shatter run scenes/lg-beam/$mk.toml $S1 --set time.subcycling=$L --end-time 2e-5 --threads $th --quiet -o ${TMPDIR:-/tmp}/sub-t-$mk-$L-$th.h5
        echo "round $r $mk threads $th L$L $(grep 'done:' ${TMPDIR:-/tmp}/sub-t-$mk-$L-$th.log | tail -1 | sed 's/^.*done: //')"
      done
    done
  done
done
uptime
