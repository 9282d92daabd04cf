#!/bin/bash
# The beam's ensembles by version (issue 28): each make-up's -weibull scene as 20 members at a
# 1 mm fine zone, each member until the impactor has had no force for 0.2 ms (time.stop), one
# thread each, and the deterministic -rs run of each make-up the same way; the page is
# `tools/lg_ensembles.py results/lg-ensembles-1mm-VERSION --name ensembles-VERSION`.
#
#   tools/ensembles.sh VERSION run MAKEUP...   # e.g. v9 HSG-FTG ANG-FTG: each one's ensemble, then its
#                                              # -rs run (JOBS=2 before it: two members at once, the
#                                              # -rs run on 2 threads)
#   tools/ensembles.sh VERSION keep [--commit] # the members' tables into runs/ (and commit them), and the page
#
# Versions (the binary's revision REV, the scenes' revision SCENE_REV):
#   v8  5936323, a55bf7f: the scenes of 2026-12-24 (every ply fine at |x| < 150 mm);
#   v9  5936323, a4817cb: the scenes of 2026-12-25 (ANG and HSG plies and the PVB beside them fine
#       over the whole beam, README "The scenes' change of 2026-12-25"). FTG-FTG's scenes are the
#       same text in both, so a v9 run of FTG-FTG first takes v8's finished members (same binary,
#       same scene text, same sets: the same members) instead of running them again;
#   v10 v9 with `time.step_bound = "assembled"` set on every run (1.21x fewer steps; its effect
#       against the meshes' spread: README "The ensembles v10"); FTG-ANG alone, the other
#       make-ups run as v11;
#   v11 v10 with each member on a mesh of its own (`--mesh-seeds`: every mesh_seed key set to the
#       member's seed; README "What decides whether the top ply crushes under the head"). Its
#       binary, ad1143b, gives v10's bits (FTG-ANG-weibull at 4 mm to 30 us, seed 3, h5diff rc 0
#       but for the probes' peak series it adds), so its -rs runs are v10's: taken from v10's kept
#       ones where they are there (RS_FROM).
#
# The runs go to results/lg-ensembles-1mm-VERSION (not in the repository: the results are too
# big). What the page and the tables need of every finished member is kept beside its result
# (its .status, .summary, .beam and .page.json, README "Ensembles kept as their tables"); `keep`
# copies those and the logs to runs/lg-ensembles-1mm-VERSION, and `run` first copies back what
# is there. So a machine without results/ (a fresh checkout) goes on from the members kept and
# committed, running only the others. The binaries are built from REV in a worktree where
# results/bin-REV lacks them (5936323: the engine of f4e2716, the exact energy at every drawn
# strength, with the kept tables, the stopped segments' walls and the moved scene), and the
# scenes are SCENE_REV's, in results/scenes-VERSION: the members' ensemble.txt names the scene by
# its absolute path and its text's hash.
set -euo pipefail
cd "$(dirname "$0")/.."
VERSION=${1:-}
case "$VERSION" in
  v8) REV=5936323 SCENE_REV=a55bf7f EARLIER=() EXTRA=() ;;
  v9) REV=5936323 SCENE_REV=a4817cb EARLIER=(v8) EXTRA=() ;;
  v10) REV=5936323 SCENE_REV=a4817cb EARLIER=() EXTRA=(--set time.step_bound=assembled) ;;
  v11) REV=ad1143b SCENE_REV=a4817cb EARLIER=() EXTRA=(--set time.step_bound=assembled) ENS=(--mesh-seeds) RS_FROM=v10 ;;
  *) sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
ENS=("${ENS[@]+"${ENS[@]}"}")   # options of the ensembles alone (not of the -rs runs)
RS_FROM=${RS_FROM:-}
shift
BIN=results/bin-$REV
SCENES=scenes-$VERSION             # under results/
OUT=lg-ensembles-1mm-$VERSION      # under results/
KEEP=runs/lg-ensembles-1mm-$VERSION
NAME=ensembles-$VERSION
SETS=(--set time.stop.probe=impactor_total --set time.stop.zero_for=2e-4 "${EXTRA[@]}")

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

# An earlier version's kept members and -rs run of a make-up whose scenes are the same text and
# whose binary is the same revision: the same runs, so they are taken instead of run again.
same_runs() {  # $1: make-up
  local mk=$1 u
  for u in "${EARLIER[@]}"; do
    [ "$("$0" "$u" rev)" = "$REV" ] || continue
    [ "$("$0" "$u" sets)" = "${SETS[*]}" ] || continue   # the same keys set on every run
    local theirs mine
    theirs=$(git show "$("$0" "$u" scene-rev):scenes/lg-beam/$mk-weibull.toml" | sha256sum)
    mine=$(sha256sum < "results/$SCENES/$mk-weibull.toml")
    [ "$theirs" = "$mine" ] || continue
    [ -d "runs/lg-ensembles-1mm-$u/$mk-ensemble" ] &&
      copy_kept "runs/lg-ensembles-1mm-$u/$mk-ensemble" "results/$OUT/$mk-ensemble" --no-clobber
    theirs=$(git show "$("$0" "$u" scene-rev):scenes/lg-beam/$mk-rs.toml" | sha256sum)
    mine=$(sha256sum < "results/$SCENES/$mk-rs.toml")
    [ "$theirs" = "$mine" ] || continue
    local f d=runs/lg-ensembles-1mm-$u/deterministic
    for f in "$d/$mk-rs" "$d/$mk-rs.log" "$d/$mk-rs.out" "$d/$mk-rs.page.json"; do
      if [ -d "$f" ]; then copy_kept "$f" "results/$OUT/deterministic/$mk-rs" --no-clobber
      elif [ -f "$f" ]; then cp -n "$f" "results/$OUT/deterministic/"; fi
    done
  done
  return 0
}

ensemble() {  # $1: make-up; the rest: extra options
  local mk=$1; shift
  (cd results && "bin-$REV/lg-impact" "$mk" --members 20 --fine 0.001 --scenes "$SCENES" --out-dir "$OUT" \
    "${SETS[@]}" "${ENS[@]+"${ENS[@]}"}" --no-pictures "$@")
}

deterministic() {
  local mk=$1-rs d=results/$OUT/deterministic
  [ -f "$d/$mk/summary.json" ] && return 0
  local from=runs/lg-ensembles-1mm-$RS_FROM/deterministic
  if [ -n "$RS_FROM" ] && [ -f "$from/$mk/summary.json" ]; then   # the same binary's bits: the same run
    copy_kept "$from/$mk" "$d/$mk" --no-clobber
    local f
    for f in "$from/$mk.log" "$from/$mk.out" "$from/$mk.page.json"; do [ -f "$f" ] && cp -n "$f" "$d/"; done
    return 0
  fi
  local go=(--threads "${JOBS:-1}" --fine 0.001 --scenes "$SCENES" --out-dir "$OUT/deterministic" "${SETS[@]}" --checkpoint-every 5e-5 --no-pictures)
  [ -f "$d/$mk.checkpoint.h5" ] && go=(--resume --threads "${JOBS:-1}" --out-dir "$OUT/deterministic" --no-pictures)
  (cd results && "bin-$REV/lg-impact" "$mk" "${go[@]}" > "$OUT/deterministic/$mk.out" 2>&1)
}

case "${1:-}" in
  rev) echo "$REV" ;;
  scene-rev) echo "$SCENE_REV" ;;
  sets) echo "${SETS[*]}" ;;
  run)
    shift
    binaries
    scenes
    mkdir -p "results/$OUT/deterministic"
    copy_kept "$KEEP" "results/$OUT" --no-clobber
    for mk in "$@"; do
      same_runs "$mk"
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
    /usr/bin/python3 tools/lg_ensembles.py "results/$OUT" --name "$NAME"   # each one's .page.json, and the page
    /usr/bin/python3 tools/ensembles_index.py   # every version's row in docs/results/ensembles-index.md
    copy_kept "results/$OUT" "$KEEP"
    n=$(find "$KEEP" -name '*.status' | wc -l)
    echo "kept in $KEEP: $n members' statuses"
    if [ "${2:-}" = --commit ]; then   # only these paths, so work in progress elsewhere stays out
      paths=("$KEEP" "docs/results/$NAME" "docs/results/$NAME.md" docs/results/ensembles-index.md)
      git add -- "${paths[@]}" && { git diff --cached --quiet -- "${paths[@]}" ||
        git commit -q -m "$VERSION ensembles kept: $n members finished (tools/ensembles.sh $VERSION keep)" -- "${paths[@]}"; }
    fi
    ;;
  *)
    sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
