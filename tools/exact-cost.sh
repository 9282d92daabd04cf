#!/bin/bash
# What the exact fracture energy of drawn strengths costs in step (issue 27, deliverable 2):
# `shatter check` of the -weibull beam scenes, seed 1, at a 1 mm fine zone (all six make-ups)
# and at 0.5 mm (FTG-FTG, ANG-FTG). Its log gives the stable step, the step with the materials'
# own penalties and the step with the penalties of the materials' own strengths.
#   tools/exact-cost.sh SHATTER SCENES_DIR OUT_DIR
# A finished case (OUT_DIR/MK-F.txt) is kept, so an interrupted run continues.
set -u
B=$1 SC=$2 OUT=$3
mkdir -p "$OUT"
for f in 0.001 0.0005; do
  for mk in FTG-FTG FTG-ANG HSG-FTG ANG-FTG FTG-HSG HSG-HSG; do
    [ $f = 0.0005 ] && [ $mk != FTG-FTG ] && [ $mk != ANG-FTG ] && continue
    out=$OUT/$mk-$f.txt
    [ -s "$out" ] && continue
    "$B" check "$SC/$mk-weibull.toml" --set bodies.{top,pvb,bottom,impactor}.refine.0.size=$f > "$out.tmp" 2>&1 && mv "$out.tmp" "$out"
    echo "$mk $f: $(grep '^stable step' "$out" | head -1)"
  done
done
