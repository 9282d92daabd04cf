#!/usr/bin/python3
"""The beam's convergence study (issue 27): ANG-FTG and FTG-FTG at fine zones of 1, 0.5 and
0.25 mm, two step safeties (0.8, the scenes' own, and 0.7), and five meshes at 0.5 mm (mesh_seed
0, Gmsh's own, and 1-4: interior nodes moved at random, engine/setup/mesh_jitter.h).

    /usr/bin/python3 tools/convergence.py run [--study v2] [--jobs 2] [--stage A1|B1|A2|B2|C]
    /usr/bin/python3 tools/convergence.py report [--study v2] [--doc docs/results]
    /usr/bin/python3 tools/convergence.py time [--study v2] [--sizes 0.001,0.0005]   # on 2 threads to 0.3 ms, alone
    /usr/bin/python3 tools/convergence.py keep [--study v2]   # the cases' small files into runs/ (to commit)
    /usr/bin/python3 tools/convergence.py recover [--study v2]   # cases whose runs are gone, from the committed report
    /usr/bin/python3 tools/convergence.py verify --study v3 --case CASE --out SCRATCH   # a kept case run again to 0.3 ms

--study v2 (the default) is the scenes as tools/lg_beam_scenes.py writes them, in
results/convergence-v2, reported in docs/results/convergence.md; --study v1 the scenes before
the fine zone grew to 150 mm and the Coulomb term came in (results/convergence, with the
variant stages A3-A7, B1m, B2m, Cm), reported in docs/results/convergence-v1.md.

`run` works in stages, each case through `lg-impact` on one thread, `--jobs` cases at once
(stage_cases: every case first to 0.3 ms, then the 1 and 0.5 mm refinement and step cases and
the mesh seeds on to 5 ms). A case continues from its checkpoint (every 50 us of simulated time) if
one is there, so an interrupted study (SIGINT/SIGTERM: the runs checkpoint and stop) goes on
where it stopped when run again; a case that has reached its stage's end is not rerun. `keep`
copies each case's summary.json, times.json, quantities.json and logs, and the frozen copies'
scenes and revision (no results, no binaries: tools/run_store.py) to runs/<study>, and `run`
copies them back first; so a checkout without results/ reports the cases kept and runs only
the others (a case kept at 0.3 ms that a later stage takes to 5 ms starts again: its checkpoint
is not kept), with the frozen revision's lg-impact built anew.
`report` reads what has finished and writes convergence.md, convergence.csv and
convergence.json: for each quantity the change per refinement, the observed order of
convergence, the change with the step, and the spread over the mesh seeds.
"""
import argparse
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_store  # noqa: E402  (keep: the cases' small files in runs/)
import lg_beam_scenes  # noqa: E402  (the bodies the scenes refine over the whole beam)

ROOT = Path(__file__).resolve().parent.parent
MAKEUPS = ["ANG-FTG", "FTG-FTG"]
SIZES = [0.001, 0.0005, 0.00025]
SAFETIES = [0.8, 0.7]
SEEDS = [0, 1, 2, 3, 4]
EARLY, LATE = 3.0e-4, 5.0e-3
BODIES_JITTERED = ["top", "pvb", "bottom"]


PENALTIES = [2e10, 2e9]                 # the impactor-top pair's normal_penalty (scenes: 2e11 Pa)
# The Coulomb term (fracture.shear_friction, README "Shear strength under pressure") in every
# glass, at every size to 0.3 ms: at mu = 0 the top ply's broken length and fragments grow
# without bound under refinement (0.06, 0.145, 1.17 m of ANG-FTG at 1, 0.5, 0.25 mm), its
# joints failing by slip under the contact's pressure; mu = 0.9 (clean glass on glass, as the
# -weibull scenes) asks whether a pressure-dependent shear strength makes them converge.
COULOMB = 0.9
# The exact fracture energy's pre-peak share (fracture.pre_peak_share, README "Exact fracture
# energy at every joint"): the scenes' 0.5 raises the FTG joints' penalty so far that it sets the
# step (1.60 times the steps of the materials' own penalties at 1 mm, 1.25 at 0.5 mm); 0.9 needs
# 1.8 times less penalty (707,440 steps to 5 ms at 1 mm against 890,870; 1,180,032 against
# 1,419,833 at 0.5 mm, `shatter check`). Stage A10 asks what it changes against the meshes' spread.
SHARE = 0.9
# The fine zone over the whole beam (stage C9, issue 27's first deliverable at 5 ms): the study's
# zone (|x| < 150 mm, graded over 40 mm to the 3 mm coarse size) holds every crack to 0.3 ms, but
# ANG-FTG's runs to 5 ms break 0.053-0.062 m of top-ply joints on the coarse mesh at 1 mm and
# 0.040 m at 0.5 mm (cracks at x = -332 to 431 mm and on the zone's edge, 148-157 mm; the cases'
# `quantities.json`). The case asks
# what the coarse mesh does to the 5 ms answers: the refine boxes of the bodies that
# tools/lg_beam_scenes.py now refines over the whole beam (whole_beam_bodies: the ANG and HSG
# plies and the PVB) run from -SPAN to SPAN, as the scenes since have them.
SPAN = 0.5
# Subcycling by power-of-two levels (time.subcycling, issue 32's lever; engine/core/subcycling.h):
# on the midpoint series' base mesh at 1 and 0.5 mm to 0.3 ms (stage A13) and its 1 mm case on to
# 5 ms (B13), against the base run on the same mesh in units of the meshes' sd. Its own frozen
# copy (`frozen-subcycling`): the midpoint copy's scenes, lg-impact of a revision with the key.
SUBCYCLING = 3


def case_name(c):
    pn = f"-pn{c['pn']:.0e}".replace("+", "") if c.get("pn") else ""
    bound = f"-{c['bound']}" if c.get("bound") else ""
    bound += f"-{c['viscous']}" if c.get("viscous") else ""
    mu = f"-mu{c['mu']:g}" if c.get("mu") else ""
    mu += f"-share{c['share']:g}" if c.get("share") else ""
    mu += f"-span{c['span'] * 1e3:g}" if c.get("span") else ""
    mu += f"-sub{c['sub']}" if c.get("sub") else ""
    return f"{c['makeup']}-h{round(c['fine'] * 1e6)}-s{c['safety']:g}-m{c['seed']}{pn}{bound}{mu}"


# The study's versions, each with its own runs, frozen binary and scenes, and report:
# v1 the scenes before the fine zone grew to |x| < 150 mm and the Coulomb term came into every
# glass (fine zone |x| < 50 mm, mu = 0), with its variants (contact penalty, step bound, the
# Coulomb term); v2 the scenes as tools/lg_beam_scenes.py writes them now, the core series only.
STUDIES = {
    "v1": dict(out="convergence", doc="convergence-v1", variants=True, before="lg-beam",
               intro="Version 1 of the study: the scenes before the fine zone grew to |x| < 150 mm and the Coulomb "
                     "term came into every glass (here the fine zone is |x| < 50 mm and mu = 0; the variant "
                     "sections add mu = 0.9 by --set). Superseded by `convergence.md` (version 2); kept for the "
                     "runs that chose the current scenes."),
    "v3": dict(out="convergence-v3", doc="convergence-v3", variants=False, before=None, seeds=[1, 2, 3, 4, 5],
               jitter=["mesh_jitter=delaunay"], midpoint=True,
               meshes="the mesh seeds (1-5, each a new triangulation; the tables' mesh 0 is seed 1)",
               intro="Version 3 of the study: the scenes of 2026-12-22 (frozen with the study's binary), each glass "
                     "ply and the PVB on a new triangulation (`mesh_jitter = \"delaunay\"` with its defaults: the "
                     "altitude floor 0.8, only the fine part's nodes moved; `engine/setup/mesh_delaunay.h`), mesh "
                     "seeds 1-5; the refinement and step series on mesh seed 1. Gmsh's own mesh (versions 1 and 2) "
                     "lays rows of edges along the faces that the cracks follow (`band-mode.md`). Two series: the "
                     "glass damping lagged (the seed's form) and at the central velocity (`time.viscous = "
                     "\"midpoint\"`). Since 2026-12-24 the beam scenes are the midpoint series' configuration "
                     "(seed 1; its runs equal the scenes' bit for bit), so that series is the study of the scenes "
                     "as `tools/lg_beam_scenes.py` writes them now."),
    "v2": dict(out="convergence-v2", doc="convergence", variants=False, before=None,
               intro="Version 2 of the study: the scenes of 2026-12-22 (fine zone |x| < 150 mm, "
                     "fracture.shear_friction = 0.9 in every glass, Gmsh's mesh, the lagged damping). Version 1 (fine zone 50 mm, "
                     "mu = 0, with variants) is `convergence-v1.md`."),
}


def cases(variants=True, seeds=SEEDS, jitter=(), midpoint=False):
    """Every case of the study, with the stage that takes it to 5 ms (None: 0.3 ms only); without
    variants only the core series (sizes and safeties, and the mesh seeds at 0.5 mm) and the
    assembled step bound's cases. The refinement and step series run on the first of `seeds`;
    `jitter` are the body keys (besides mesh_seed) every case sets on the jittered bodies."""
    out = []
    base = seeds[0]
    for mk in MAKEUPS:
        for h in SIZES:
            for s in SAFETIES:
                late = {0.001: "B1", 0.0005: "B2"}.get(h)
                out.append(dict(makeup=mk, fine=h, safety=s, seed=base, late=late))
        for k in seeds[1:]:
            out.append(dict(makeup=mk, fine=0.0005, safety=0.8, seed=k, late="C"))
        # The stable step measured on the assembled mesh (time.step_bound, issue 32) at 0.5 mm.
        out.append(dict(makeup=mk, fine=0.0005, safety=0.8, seed=base, late=None, bound="assembled"))
        # The viscous damping at the central velocity (time.viscous = "midpoint", issue 32) as a
        # series of its own: every size and safety (stage A8 at 1 and 0.5 mm, A9 at 0.25 mm), its
        # own mesh seeds at 0.5 mm (A8), and the 1 mm case on to 5 ms (stage B8) beside the lagged
        # one (B1), the 0.5 mm one (B9) beside B2's.
        if midpoint:
            for h in SIZES:
                for s in SAFETIES:
                    late = {(0.001, 0.8): "B8", (0.0005, 0.8): "B9"}.get((h, s))
                    out.append(dict(makeup=mk, fine=h, safety=s, seed=base, late=late, viscous="midpoint"))
            for k in seeds[1:]:
                out.append(dict(makeup=mk, fine=0.0005, safety=0.8, seed=k, late=None, viscous="midpoint"))
            # Its meshes at 1 mm on to 5 ms (stage C8): the spread at 5 ms at the ensembles' size. A
            # make-up the scenes now refine over the whole beam keeps the one C8 case it ran with
            # the zone of before (seed 2); its other meshes run with the whole-beam zone (C9).
            whole = lg_beam_scenes.whole_beam_bodies(mk)
            for k in seeds[1:2] if whole else seeds[1:]:
                out.append(dict(makeup=mk, fine=0.001, safety=0.8, seed=k, late="C8", viscous="midpoint"))
            # On its base mesh at 1 and 0.5 mm: the pre-peak share SHARE (stage A10) and the assembled
            # step bound (A11, its 1 mm case on to 5 ms in B11, beside B8's and C8's); both together
            # at 0.5 mm (A11).
            mid = dict(makeup=mk, safety=0.8, seed=base, late=None, viscous="midpoint")
            for h in SIZES[:2]:
                out.append(dict(mid, fine=h, share=SHARE))
            for h in SIZES[:2]:
                out.append(dict(mid, fine=h, bound="assembled", late="B11" if h == 0.001 else None))
            out.append(dict(mid, fine=0.0005, bound="assembled", share=SHARE))
            for h in SIZES[:2]:
                out.append(dict(mid, fine=h, sub=SUBCYCLING, late="B13" if h == 0.001 else None))
            # The whole beam fine where the scenes now have it: at 1 mm to 5 ms on every mesh (stage
            # C9: the spread at 5 ms of the scenes now), at 0.5 mm to 0.3 ms on the base mesh (A12,
            # against the five meshes there).
            if whole:
                for k in seeds:
                    out.append(dict(mid, seed=k, fine=0.001, span=SPAN, late="C9"))
                out.append(dict(mid, fine=0.0005, span=SPAN))
        if not variants:
            continue
        for pn in PENALTIES:  # the contact penalty, a numerical parameter, at 0.5 mm
            out.append(dict(makeup=mk, fine=0.0005, safety=0.8, seed=0, late=None, pn=pn))
        # The Coulomb term's own series, the same configurations as mu = 0's: every size and
        # safety, and the mesh seeds at 0.5 mm, with the stage that takes each to 5 ms.
        for h in SIZES:
            for s in SAFETIES:
                late = {0.001: "B1m", 0.0005: "B2m"}.get(h)
                out.append(dict(makeup=mk, fine=h, safety=s, seed=0, late=late, mu=COULOMB))
        for k in SEEDS[1:]:
            out.append(dict(makeup=mk, fine=0.0005, safety=0.8, seed=k, late="Cm", mu=COULOMB))
    for c in out:
        c["jitter"] = list(jitter)
    return out


# A5: the Coulomb term at every size (safety 0.8, seed 0); A6: its step and mesh-seed cases at 1
# and 0.5 mm; A7: its 0.25 mm case at safety 0.7; B1m, B2m, Cm: its cases on to 5 ms.
STAGES = ["A1", "B1", "A2", "A3", "A4", "A5", "A6", "B1m", "B2", "C", "A7", "B2m", "Cm", "A8", "B8", "A9", "B9", "C8",
          "A10", "A11", "B11", "C9", "A12", "A13", "B13"]


def stage_cases(stage, variants=True, seeds=SEEDS, jitter=(), midpoint=False):
    """(case, end time) of one stage, cheapest first: A1 the 1 and 0.5 mm cases to 0.3 ms, B1 the
    1 mm ones on to 5 ms, A2 the 0.25 mm ones to 0.3 ms, A3 the contact penalty's cases at 0.5 mm
    to 0.3 ms, A4 the assembled step bound's at 0.5 mm to 0.3 ms, A5 the Coulomb term's at every
    size to 0.3 ms, A6 its step and mesh-seed cases to 0.3 ms, A7 its 0.25 mm step case, B2 the
    0.5 mm refinement and step cases on to 5 ms, C the mesh seeds on to 5 ms; B1m, B2m and Cm take
    the Coulomb term's cases on to 5 ms as B1, B2 and C do the others."""
    every = cases(variants, seeds, jitter, midpoint)
    if stage == "A1":
        todo = [(c, EARLY) for c in every if c["fine"] >= 0.0005 and not c.get("pn") and not c.get("mu")
                and not c.get("viscous")]
    elif stage == "A8":
        todo = [(c, EARLY) for c in every if c.get("viscous") and c["fine"] >= 0.0005 and c["late"] != "C8"
                and not c.get("share") and not c.get("bound") and not c.get("span")]
    elif stage == "A9":
        todo = [(c, EARLY) for c in every if c.get("viscous") and c["fine"] < 0.0005]
    elif stage == "A10":
        todo = [(c, EARLY) for c in every if c.get("share") and not c.get("bound")]
    elif stage == "A11":
        todo = [(c, EARLY) for c in every if c.get("viscous") and c.get("bound")]
    elif stage == "A13":
        todo = [(c, EARLY) for c in every if c.get("sub")]
    elif stage == "A12":
        todo = [(c, EARLY) for c in every if c.get("span") and c["late"] is None]
    elif stage == "A2":
        todo = [(c, EARLY) for c in every if c["fine"] < 0.0005 and not c.get("mu") and not c.get("viscous")]
    elif stage == "A5":
        todo = [(c, EARLY) for c in every if c.get("mu") and c["safety"] == 0.8 and c["seed"] == 0]
    elif stage == "A6":
        todo = [(c, EARLY) for c in every if c.get("mu") and c["fine"] >= 0.0005 and (c["safety"], c["seed"]) != (0.8, 0)]
    elif stage == "A7":
        todo = [(c, EARLY) for c in every if c.get("mu") and c["fine"] < 0.0005 and c["safety"] != 0.8]
    elif stage == "A3":
        todo = [(c, EARLY) for c in every if c.get("pn")]
    elif stage == "A4":
        todo = [(c, EARLY) for c in every if c.get("bound") and not c.get("viscous")]
    else:
        todo = [(c, LATE) for c in every if c["late"] == stage]
    # The refinement series (safety 0.8, seed 0) of every make-up before the step and seed cases.
    return sorted(todo, key=lambda ce: (-ce[0]["fine"], ce[0]["seed"], -ce[0]["safety"], ce[0]["makeup"]))


def reached(out, c):
    """The end time the case's summary says it reached (0: none)."""
    p = out / case_name(c) / c["makeup"] / "summary.json"
    if not p.exists():
        return 0.0
    return json.loads(p.read_text())["end_time"]


def freeze(out, name="frozen"):
    """The study's own copy of lg-impact and the beam scenes, made at its first run, so that a
    rebuild or a regenerated scene while it runs changes none of its cases (the revision is
    recorded beside them). The step bound's cases have their own copy (`frozen-step-bound`),
    and the Coulomb term's theirs (`frozen-coulomb`): the study's first copy predates the keys.
    A copy whose scenes and revision came back from the store (runs/, `keep`) without its
    binary gets that revision's lg-impact, built in a worktree (build_revision)."""
    f = out / name
    kept = (f / "revision.txt").read_text().strip().removesuffix("-dirty") if (f / "revision.txt").exists() else None
    if not kept and not (f / "lg-impact").exists():
        f.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / "build" / "lg-impact", f / "lg-impact")
        shutil.copytree(ROOT / "scenes" / "lg-beam", f / "scenes", dirs_exist_ok=True)
        rev = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"], capture_output=True, text=True)
        (f / "revision.txt").write_text(rev.stdout)
        return f
    if kept and not (f / "lg-impact").exists():
        shutil.copy2(build_revision(kept), f / "lg-impact")
    if kept and not (f / "scenes").exists():  # the scenes as that revision committed them
        (f / "scenes").mkdir()
        names = subprocess.run(["git", "-C", str(ROOT), "ls-tree", "--name-only", kept, "scenes/lg-beam/"],
                               capture_output=True, text=True, check=True).stdout.split()
        for n in names:
            (f / "scenes" / Path(n).name).write_text(
                subprocess.run(["git", "-C", str(ROOT), "show", f"{kept}:{n}"], capture_output=True, text=True,
                               check=True).stdout)
    return f


def build_revision(rev):
    """lg-impact of revision rev, built (Release, without tests) in the worktree results/src-REV."""
    src = ROOT / "results" / f"src-{rev}"
    if not src.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(src), rev], check=True)
    subprocess.run(["cmake", "-S", str(src), "-B", str(src / "build"), "-DCMAKE_BUILD_TYPE=Release",
                    "-DSHATTER_BUILD_TESTS=OFF", "-DSHATTER_BUILD_BENCH=OFF"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(src / "build"), "-j2", "--target", "lg-impact"], check=True,
                   stdout=subprocess.DEVNULL)
    return src / "build" / "lg-impact"


def frozen_name(c, coulomb=False):
    """The frozen copy a case runs with: its variant's own where it has one."""
    return ("frozen-subcycling" if c.get("sub") else "frozen-midpoint" if c.get("viscous")
            else "frozen-step-bound" if c.get("bound") else "frozen-coulomb" if coulomb and c.get("mu") else "frozen")


def command(out, c, end, threads=1, d=None, checkpoints=True):
    """The case's lg-impact command to `end` (its own folder unless `d`; checkpointing every
    50 us unless not `checkpoints`, and continued from its checkpoint where one is there)."""
    d = d or out / case_name(c)
    # v1's variants have their own copies (made after its first); a study without them uses its one copy.
    own = frozen_name(c, coulomb=True)
    f = freeze(out, own if (out / own).exists() else "frozen")
    lg = str(f / "lg-impact")
    common = (["--end-time", repr(end), "--threads", str(threads), "--out-dir", str(d), "--no-pictures", "--quiet"]
              + (["--checkpoint-every", "5e-5"] if checkpoints else []) + ["--scenes", str(f / "scenes")])
    if (d / f"{c['makeup']}.checkpoint.h5").exists():
        return [lg, c["makeup"], "--resume"] + common
    sets = [f"time.safety={c['safety']!r}"] + [f"bodies.{b}.mesh_seed={c['seed']}" for b in BODIES_JITTERED]
    sets += [f"bodies.{b}.{kv}" for b in BODIES_JITTERED for kv in c.get("jitter", [])]
    if c.get("pn"):
        sets.append(f"contact.pairs.0.normal_penalty={c['pn']!r}")
    if c.get("bound"):
        sets.append(f"time.step_bound={c['bound']}")
    if c.get("viscous"):
        sets.append(f"time.viscous={c['viscous']}")
    if c.get("sub"):
        sets.append(f"time.subcycling={c['sub']}")
    if c.get("mu"):
        sets += [f"materials.{g}.fracture.shear_friction={c['mu']!r}" for g in ("ang", "hsg", "ftg")]
    if c.get("share"):
        sets += [f"materials.{g}.fracture.pre_peak_share={c['share']!r}" for g in ("ang", "hsg", "ftg")]
    if c.get("span"):
        sets += span_sets((f / "scenes" / f"{c['makeup']}.toml").read_text(), c["span"],
                          lg_beam_scenes.whole_beam_bodies(c["makeup"]))
    return [lg, c["makeup"], "--fine", repr(c["fine"])] + common + ["--set"] + sets


def span_sets(scene_text, half, bodies):
    """--set values that widen the first refine box of each of `bodies` to |x| < half, its
    heights as the scene gives them."""
    sets = []
    for b in tomllib.loads(scene_text)["bodies"]:
        if b["name"] in bodies:
            lo, hi = b["refine"][0]["min"], b["refine"][0]["max"]
            sets += [f"bodies.{b['name']}.refine.0.min=[{-half!r},{lo[1]!r}]",
                     f"bodies.{b['name']}.refine.0.max=[{half!r},{hi[1]!r}]"]
    return sets


def log_time(out, c, end, wall, rc):
    p = out / case_name(c) / "times.json"
    rows = json.loads(p.read_text()) if p.exists() else []
    rows.append(dict(end=end, wall_seconds=wall, rc=rc, threads=1, finished=time.strftime("%Y-%m-%dT%H:%M:%S")))
    p.write_text(json.dumps(rows, indent=1) + "\n")


def simulated_time(out, c):
    """The simulated time a case's run log last reached (its checkpoints say it every 50 us)."""
    log = out / case_name(c) / f"{c['makeup']}.log"
    if not log.exists():
        return 0.0
    with open(log, "rb") as f:
        f.seek(max(0, log.stat().st_size - 4000))
        tail = f.read().decode(errors="replace")
    hits = re.findall(r"\(t = ([0-9.eE+-]+) s\)", tail)
    return float(hits[-1]) if hits else 0.0


def progress_line(out, stage, running):
    """Each running case's simulated time and, from its rate since it started here, its ETA."""
    parts = []
    for p, c, e, start, _, t_start in running:
        t = simulated_time(out, c)
        rate = (t - t_start) / max(time.time() - start, 1.0)
        eta = f"ETA {(e - t) / rate / 60:.0f} min" if rate > 0 and t > t_start else "ETA after its first checkpoint"
        parts.append(f"{case_name(c)} at {t * 1e3:.3f} of {e * 1e3:g} ms, {eta}")
    return f"stage {stage}: " + "; ".join(parts)


def run_stage(out, stage, jobs, variants=True, seeds=SEEDS, jitter=(), midpoint=False):
    todo = [(c, e) for c, e in stage_cases(stage, variants, seeds, jitter, midpoint) if reached(out, c) < e * (1 - 1e-9)]
    running, t0, done, stopped = [], time.time(), 0, 0
    last = time.time()
    stop = {"now": False}

    def on_signal(sig, _):
        print(f"stage {stage}: stopped by signal {signal.Signals(sig).name}; the runs checkpoint and stop", flush=True)
        stop["now"] = True
        for p, *_ in running:
            p.send_signal(sig)
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    total = len(todo)
    while (todo and not stop["now"]) or running:
        while todo and len(running) < jobs and not stop["now"]:
            c, e = todo.pop(0)
            (out / case_name(c)).mkdir(parents=True, exist_ok=True)
            log = open(out / case_name(c) / "lg-impact.out", "a")
            p = subprocess.Popen(command(out, c, e), stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
            running.append((p, c, e, time.time(), log, simulated_time(out, c)))
        time.sleep(2)
        if running and time.time() - last > 300:
            print(progress_line(out, stage, running), flush=True)
            last = time.time()
        for item in list(running):
            p, c, e, start, log, _ = item
            if p.poll() is None:
                continue
            running.remove(item)
            log.close()
            log_time(out, c, e, time.time() - start, p.returncode)
            # A case that a signal stopped (rc 130) or that failed is not done: it continues, or is
            # reported, on the next run.
            done += p.returncode == 0
            stopped += p.returncode == 130
            el = time.time() - t0
            eta = f"ETA {el / done * (total - done) / 60:.0f} min" if done else "no ETA before a case is done"
            print(f"stage {stage}: {case_name(c)} to {e * 1e3:g} ms rc {p.returncode} in {time.time() - start:.0f} s; "
                  f"{done}/{total} done, {stopped} stopped, {len(running)} running, elapsed {el / 60:.1f} min, {eta}",
                  flush=True)
    return 130 if stop["now"] else 0


def time_configs(out, sizes, threads=2, seed=0, jitter=(), viscous=None, safeties=SAFETIES):
    """Each configuration of the refinement and step series (the study's base mesh `seed`, its
    `jitter` keys, the lagged damping or `viscous`) on `threads` threads to 0.3 ms, one after
    another, with nothing else of the study running (the runner must be stopped): out/timing.json,
    the process's wall seconds and the stepping seconds of its summary."""
    tp = out / "timing.json"
    rows = json.loads(tp.read_text())["rows"] if tp.exists() else []
    rows = [r for r in rows if r["fine"] not in sizes or r["safety"] not in safeties or r.get("viscous") != viscous]
    for mk in MAKEUPS:
        for h in sizes:
            for s in safeties:
                c = dict(makeup=mk, fine=h, safety=s, seed=seed, jitter=list(jitter), **({"viscous": viscous} if viscous else {}))
                d = out / "timing" / case_name(c)
                shutil.rmtree(d, ignore_errors=True)
                cmd = command(out, c, EARLY, threads=threads, d=d, checkpoints=False)
                t0 = time.time()
                rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
                wall = time.time() - t0
                summ = json.loads((d / mk / "summary.json").read_text()) if rc == 0 else {}
                rows.append(dict(makeup=mk, fine=h, safety=s, threads=threads, rc=rc, wall_seconds=wall,
                                 stepping_seconds=summ.get("run", {}).get("wall_seconds"),
                                 steps=summ.get("run", {}).get("steps"), triangles=summ.get("run", {}).get("triangles"),
                                 **({"viscous": viscous} if viscous else {})))
                print(f"timing {case_name(c)}: {wall:.1f} s on {threads} threads (rc {rc})", flush=True)
                shutil.rmtree(d, ignore_errors=True)
    load = os.getloadavg()
    (out / "timing.json").write_text(json.dumps(dict(rows=rows, loadavg_after=load,
                                                     when=time.strftime("%Y-%m-%dT%H:%M:%S")), indent=1) + "\n")
    return 0


def verify(store, out, every, name):
    """Runs the kept case `name` again to 0.3 ms in out (a scratch folder: its frozen copy's
    scenes and revision from the store, the binary built from the revision) and compares its
    quantities with the kept ones; 0 where every one is equal."""
    sys.path.insert(0, str(ROOT / "tools"))
    import convergence_report
    c = next((c for c in every if case_name(c) == name), None)
    kept = store / str(name) / "quantities.json"
    if c is None or not kept.exists():
        sys.exit(f"convergence.py verify: no kept case {name!r} in {store}")
    own = frozen_name(c)
    run_store.copy(store / own, out / own, no_clobber=True)  # its revision (and scenes, where kept)
    d = out / name
    t0 = time.time()
    subprocess.run(command(out, c, EARLY, checkpoints=False), check=True, cwd=ROOT)
    q = convergence_report.quantities(d / f"{c['makeup']}.h5", d / c["makeup"] / "summary.json", EARLY)
    old = json.loads(kept.read_text())["early"]
    differ = {k: (q.get(k), old.get(k)) for k in sorted(set(q) | set(old)) if q.get(k) != old.get(k)}
    print(f"{name} to {EARLY * 1e3:g} ms again with {own} ({(out / own / 'revision.txt').read_text().strip()}), "
          f"{time.time() - t0:.0f} s: " + ("every quantity equal to the kept one" if not differ else f"differs: {differ}"))
    return 1 if differ else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["run", "report", "time", "keep", "recover", "verify"])
    ap.add_argument("--case", default=None, help="verify: the kept case to run again to 0.3 ms (its folder's name)")
    ap.add_argument("--study", choices=sorted(STUDIES), default="v2")
    ap.add_argument("--out", default=None, help="the study's runs (default results/convergence-v2, v1: results/convergence)")
    ap.add_argument("--doc", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--stage", choices=STAGES + ["all"], default="all")
    ap.add_argument("--sizes", default=",".join(repr(h) for h in SIZES), help="time: the fine-zone sizes to time")
    ap.add_argument("--viscous", default=None, choices=["midpoint"], help="time: the midpoint series' configurations")
    ap.add_argument("--safeties", default=",".join(repr(x) for x in SAFETIES), help="time: the step safeties to time")
    ap.add_argument("--force", action="store_true", help="report: write it even from fewer runs than it reports now")
    a = ap.parse_args()
    study = STUDIES[a.study]
    out = Path(a.out) if a.out else ROOT / "results" / study["out"]
    if a.what == "time":
        seeds = study.get("seeds", SEEDS)
        return time_configs(out, [float(x) for x in a.sizes.split(",")], seed=seeds[0], jitter=study.get("jitter", ()),
                            viscous=a.viscous, safeties=[float(x) for x in a.safeties.split(",")])
    store = ROOT / "runs" / study["out"]
    if a.what == "keep":  # the cases' small files (no results) into runs/, to commit
        return print(f"kept {run_store.copy(out, store)} files of {out} in {store}")
    every = cases(study["variants"], study.get("seeds", SEEDS), study.get("jitter", ()), study.get("midpoint", False))
    if a.what == "recover":  # the kept files of cases whose runs are gone, from the committed report
        import convergence_recover
        made = convergence_recover.recover(store, Path(a.doc), study["doc"], every, case_name, EARLY, LATE)
        return print(f"recovered {len(made)} cases into {store} from {Path(a.doc) / study['doc']}.csv and .md")
    if a.what == "verify":
        return verify(store, out, every, a.case)
    run_store.copy(store, out, no_clobber=True)  # what a checkout without results/ has kept
    if a.what == "run":
        for st in (STAGES if a.stage == "all" else [a.stage]):
            if run_stage(out, st, a.jobs, study["variants"], study.get("seeds", SEEDS), study.get("jitter", ()),
                         study.get("midpoint", False)):
                return 130
        return 0
    sys.path.insert(0, str(ROOT / "tools"))
    import convergence_report
    before = ROOT / "results" / study["before"] if study["before"] else None
    meshes = study.get("meshes", convergence_report.MESHES_V2)
    return convergence_report.write(out, Path(a.doc), every, case_name, EARLY, LATE, before,
                                    name=study["doc"], intro=study["intro"], study=a.study,
                                    seeds=study.get("seeds", SEEDS), meshes=meshes, force=a.force)


if __name__ == "__main__":
    sys.exit(main())
