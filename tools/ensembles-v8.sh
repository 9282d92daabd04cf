#!/bin/bash
# The v8 ensembles (issue 28): each make-up's -weibull scene as 20 members at a 1 mm fine zone,
# each member until the impactor has had no force for 0.2 ms (time.stop), one thread each, and
# the deterministic -rs run of each make-up the same way; the page is
# `tools/lg_ensembles.py results/lg-ensembles-1mm-v8 --name ensembles-v8`.
#
#   tools/ensembles-v8.sh run MAKEUP...   # e.g. FTG-ANG HSG-FTG: each one's ensemble, then its -rs run
#                                         # (JOBS=2 before it: two members at once, the -rs run on 2 threads)
#   tools/ensembles-v8.sh keep [--commit] # the members' tables into runs/ (and commit them), and the page
#
# The runs go to results/lg-ensembles-1mm-v8 (not in the repository: the results are too big).
# What the page and the tables need of every finished member is kept beside its result (its
# .status, .summary, .beam and .page.json, README "Ensembles kept as their tables"); `keep`
# copies those and the logs to runs/lg-ensembles-1mm-v8, and `run` first copies back what
# is there. So a machine without results/ (a fresh checkout) goes on from the members kept
# and committed, running only the others. The binaries are built from revision REV in a worktree
# where results/bin-REV lacks them (REV: the engine of f4e2716, the exact energy at every drawn
# strength, with the kept tables, the stopped segments' walls and the moved scene; no change to
# the results since f4e2716: the members of 2026-12-24 ran e84e572's binary, the same engine), and the scenes are
# SCENE_REV's, in results/scenes-v8: the members' ensemble.txt names the scene by its absolute
# path and its text's hash, so they stay there.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
REV=5936323
SCENE_REV=a55bf7f
BIN=results/bin-$REV
SCENES=scenes-v8               # under results/
OUT=lg-ensembles-1mm-v8        # under results/
KEEP=runs/lg-ensembles-1mm-v8
SETS=(--set time.stop.probe=impactor_total --set time.stop.zero_for=2e-4)

binaries() {
  [ -x "$BIN/lg-impact" ] && [ -x "$BIN/shatter" ] && return
  local src=results/src-$REV
  [ -d "$src" ] || git worktree add --detach "$src" "$REV"
  cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release -DSHATTER_BUILD_TESTS=OFF -DSHATTER_BUILD_BENCH=OFF > /dev/null
  cmake --build "$src/build" -j2 --target shatter lg-impact > /dev/null
  mkdir -p "$BIN"
  cp "$src/build/shatter" "$src/build/lg-impact" "$BIN/"
}

scenes() {
  [ -d "results/$SCENES" ] && return
  mkdir -p "results/$SCENES"
  for f in $(git ls-tree --name-only "$SCENE_REV" scenes/lg-beam/); do
    git show "$SCENE_REV:$f" > "results/$SCENES/$(basename "$f")"
  done
}

copy_kept() { /usr/bin/python3 tools/run_store.py copy "$@"; }   # finished members' small files

ensemble() {  # $1: make-up; the rest: extra options
  local mk=$1; shift
  (cd results && "bin-$REV/lg-impact" "$mk" --members 20 --fine 0.001 --scenes "$SCENES" --out-dir "$OUT" \
    "${SETS[@]}" --no-pictures "$@")
}

deterministic() {
  local mk=$1-rs d=results/$OUT/deterministic
  [ -f "$d/$mk/summary.json" ] && return 0
  local go=(--threads "${JOBS:-1}" --fine 0.001 --scenes "$SCENES" --out-dir "$OUT/deterministic" "${SETS[@]}" --checkpoint-every 5e-5 --no-pictures)
  [ -f "$d/$mk.checkpoint.h5" ] && go=(--resume --threads "${JOBS:-1}" --out-dir "$OUT/deterministic" --no-pictures)
  (cd results && "bin-$REV/lg-impact" "$mk" "${go[@]}" > "$OUT/deterministic/$mk.out" 2>&1)
}

case "${1:-}" in
  run)
    shift
    binaries
    scenes
    mkdir -p "results/$OUT/deterministic"
    copy_kept "$KEEP" "results/$OUT" --no-clobber
    for mk in "$@"; do
      ensemble "$mk" --jobs "${JOBS:-1}" --checkpoint-every 5e-5
      deterministic "$mk"
    done
    ;;
  keep)
    binaries
    scenes
    for d in results/$OUT/*-ensemble; do
      [ -d "$d" ] || continue
      mk=$(basename "$d" -ensemble)
      ensemble "$mk" --analyse-only --quiet   # each finished member's .beam
    done
    /usr/bin/python3 tools/lg_ensembles.py "results/$OUT" --name ensembles-v8   # each one's .page.json, and the page
    copy_kept "results/$OUT" "$KEEP"
    n=$(find "$KEEP" -name '*.status' | wc -l)
    echo "kept in $KEEP: $n members' statuses"
    if [ "${2:-}" = --commit ]; then   # only these paths, so work in progress elsewhere stays out
      paths=("$KEEP" docs/results/ensembles-v8 docs/results/ensembles-v8.md)
      git add -- "${paths[@]}" && { git diff --cached --quiet -- "${paths[@]}" ||
        git commit -q -m "v8 ensembles kept: $n members finished (tools/ensembles-v8.sh keep)" -- "${paths[@]}"; }
    fi
    ;;
  *)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
