"""The quantities of the beam's convergence study from its runs, and their report
(tools/convergence.py report). Each quantity is measured at the study's early time (0.3 ms,
every run) and, for the runs that reached it, at 5 ms."""
import csv
import json
import math
import re
import tomllib
from pathlib import Path

import h5py
import numpy as np

from lg_beam_scenes import fine_zone  # tools/ is on the path (tools/convergence.py puts it there)

QUANTITIES_VERSION = 3     # bump when quantities() changes: the cached ones are read again
CONTACT_DEPTH = 0.002     # m: a top-ply break this close to the impacted face is under the head
CONE_HALF = 0.05          # m: the cone measures D1, D2 count the face crossings within |x| < 50 mm
FACE_TOL = 1e-7           # m: a node on a ply's face
CLUSTER = 5e-4            # m: crossings closer than this are one crack


def body_names(f):
    scene = tomllib.loads(f["meta/scene"][()].decode())
    return [b["name"] for b in scene["bodies"]]


def zone_of(f, body="top"):
    """|x| where a body's fine zone ends and where its transition to the coarse size ends (its
    first refine box in the run's own scene, as tools/lg_beam_scenes.py writes it)."""
    half, width = fine_zone(tomllib.loads(f["meta/scene"][()].decode()), body)
    return half, half + width


def load(h5):
    """What the quantities need from one result."""
    f = h5py.File(h5, "r")
    r = dict(names=body_names(f), zone={p: zone_of(f, p) for p in ("top", "bottom")}, nodes=f["mesh/nodes"][:], joints=f["mesh/joints"][:],
             triangles=f["mesh/triangles"][:],
             law=f["mesh/joint_law"][:], node_body=f["mesh/node_body"][:], tri_body=f["mesh/triangle_body"][:],
             t=f["series/time"][:], fy=f["series/probes/impact/force_y"][:],
             bj=f["events/joint_breaks/joint"][:], bt=f["events/joint_breaks/time"][:],
             bb=f["events/joint_breaks/body"][:], by=f["events/joint_breaks/y"][:], delam={}, frames=[])
    for name in f["series/interfaces"]:
        g = f["series/interfaces"][name]
        r["delam"][name] = (g["broken_mode_I_length"][:], g["broken_mode_II_length"][:])
    for k in f["frames"]:
        r["frames"].append((float(f["frames"][k].attrs["time"]), f["frames"][k]["triangles/fragment"][:]))
    f.close()
    return r


def faces(r, body):
    """The lower and upper face heights of a ply (the extremes of its nodes)."""
    y = r["nodes"][r["node_body"] == body, 1]
    return y.min(), y.max()


def crossings(r, body, y_face, until):
    """x of the cracks that reach a face of a ply by `until` (joints broken with an end on the
    face), clustered within CLUSTER."""
    sel = (r["bb"] == body) & (r["bt"] <= until)
    xs = []
    for j in r["bj"][sel]:
        for n in r["joints"][j, :2]:
            if abs(r["nodes"][n, 1] - y_face) < FACE_TOL:
                xs.append(r["nodes"][n, 0])
    xs = sorted(xs)
    out = []
    for x in xs:
        if not out or x - out[-1][-1] > CLUSTER:
            out.append([x])
        else:
            out[-1].append(x)
    return [float(np.mean(c)) for c in out]


def span(xs):
    inner = [x for x in xs if abs(x) < CONE_HALF]
    return (max(inner) - min(inner)) * 1e3 if len(inner) >= 2 else None


def broken_length(r, body, until, zone=None):
    """Length of the ply's joints broken by `until`; zone (lo, hi): only those with |x| of the
    midpoint in [lo, hi)."""
    sel = (r["bb"] == body) & (r["bt"] <= until)
    J = r["joints"][r["bj"][sel]]
    d = r["nodes"][J[:, 1]] - r["nodes"][J[:, 0]]
    h = np.hypot(d[:, 0], d[:, 1])
    if zone:
        x = np.abs(0.5 * (r["nodes"][J[:, 0], 0] + r["nodes"][J[:, 1], 0]))
        h = h[(x >= zone[0]) & (x < zone[1])]
    return float(h.sum())


def damaged_area(r, body, until):
    """Area of the ply's triangles that have lost a joint by `until`, m^2. A crack adds about
    its length times the size (a share that vanishes under refinement); a crushed zone, where
    every joint is broken, adds its own area, whatever the size: so a converging damaged area
    with a broken length that doubles at each halving says the damage is a zone of that area."""
    sel = (r["bb"] == body) & (r["bt"] <= until)
    tri_of = np.full(len(r["nodes"]), -1, dtype=np.int64)
    T = r["triangles"]
    for k in range(3):
        tri_of[T[:, k]] = np.arange(len(T))
    hit = np.unique(tri_of[r["joints"][r["bj"][sel]].ravel()])
    hit = hit[hit >= 0]
    P = r["nodes"][T[hit]]
    a = 0.5 * np.abs((P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1]) - (P[:, 2, 0] - P[:, 0, 0]) * (P[:, 1, 1] - P[:, 0, 1]))
    return float(a.sum())


def fragments(r, body, at):
    """Fragments of a ply in the last frame at or before `at`."""
    fr = [fr for (t, fr) in r["frames"] if t <= at * (1 + 1e-9)]
    if not fr:
        return None
    ids = fr[-1][r["tri_body"] == body]
    return int(len(np.unique(ids)))


def at_time(t, series, when):
    i = int(np.searchsorted(t, when * (1 + 1e-9), side="right")) - 1
    return float(series[max(i, 0)])


def quantities(h5, summary, when):
    """The study's quantities of one run at time `when` (s)."""
    r = load(h5)
    s = json.loads(Path(summary).read_text())
    top, bottom = r["names"].index("top"), r["names"].index("bottom")
    t0 = s["contact"]["first"] or 0.0
    q = {"dt_s": s["run"]["dt"]}
    for name, b in (("top", top), ("bottom", bottom)):
        tb = r["bt"][(r["bb"] == b) & (r["bt"] <= when)]
        q[f"first_break_{name}_us"] = float((tb.min() - t0) * 1e6) if len(tb) else None
        q[f"broken_length_{name}_m"] = broken_length(r, b, when)
        q[f"damaged_area_{name}_mm2"] = damaged_area(r, b, when) * 1e6
        q[f"fragments_{name}"] = fragments(r, b, when)
        lo, hi = faces(r, b)
        for face, y in (("upper", hi), ("lower", lo)):
            xs = crossings(r, b, y, when)
            q[f"crossings_{name}_{face}"] = len(xs)
            q[f"crossings_{name}_{face}_mm"] = " ".join(f"{x * 1e3:.1f}" for x in xs)
    lo, hi = faces(r, top)
    # The top ply's first break split by where it lies: within CONTACT_DEPTH of the impacted face
    # (damage under the head) or in the ply's lower half (a crack through the ply, or one from its
    # lower face). One number for both is bimodal over meshes (the FTG ply's 1-10 us or 60-110 us).
    sel = (r["bb"] == top) & (r["bt"] <= when)
    for key, m in (("contact", r["by"] > hi - CONTACT_DEPTH), ("lower", r["by"] < 0.5 * (lo + hi))):
        tb = r["bt"][sel & m]
        q[f"first_break_top_{key}_us"] = float((tb.min() - t0) * 1e6) if len(tb) else None
    for zone, part in (("graded", lambda z: z), ("coarse", lambda z: (z[1], 1.0))):
        q[f"broken_length_{zone}_m"] = sum(broken_length(r, ply, when, part(r["zone"][name]))
                                           for ply, name in ((top, "top"), (bottom, "bottom")))
    q["D1_mm"] = span(crossings(r, top, hi, when))
    q["D2_mm"] = span(crossings(r, top, lo, when))
    m = r["t"] <= when * (1 + 1e-9)
    f = np.abs(r["fy"][m])
    q["peak_force_kN"] = float(f.max() * 1e-3) if len(f) else None
    q["impulse_Ns"] = float(np.trapz(f, r["t"][m]))
    for mode, k in (("I", 0), ("II", 1)):
        q[f"delaminated_mode_{mode}_mm"] = sum(at_time(r["t"], v[k], when) for v in r["delam"].values()) * 1e3
    if when > 1e-3:
        sf = s.get("seed_force", {})
        q["contact_ms"] = sf.get("duration", 0) * 1e3 if sf.get("duration") is not None else None
        q["full_peak_kN"] = sf.get("full_peak", 0) * 1e-3 if sf.get("full_peak") is not None else None
    return q


NUMERIC = ["first_break_top_us", "first_break_top_contact_us", "first_break_top_lower_us", "first_break_bottom_us", "peak_force_kN", "impulse_Ns", "full_peak_kN",
           "contact_ms", "D1_mm", "D2_mm", "broken_length_top_m", "broken_length_bottom_m",
           "damaged_area_top_mm2", "damaged_area_bottom_mm2",
           "broken_length_graded_m", "broken_length_coarse_m",
           "delaminated_mode_I_mm", "delaminated_mode_II_mm", "fragments_top", "fragments_bottom",
           "crossings_top_upper", "crossings_top_lower", "crossings_bottom_upper", "crossings_bottom_lower"]
LABEL = {"first_break_top_us": "first break, top ply (us after contact)",
         "first_break_top_contact_us": "first break within 2 mm of the impacted face (us after contact)",
         "first_break_top_lower_us": "first break in the top ply's lower half (us after contact)",
         "first_break_bottom_us": "first break, bottom ply (us after contact)",
         "peak_force_kN": "peak impact force, raw (kN/m)", "impulse_Ns": "impulse (N s/m)",
         "full_peak_kN": "full peak, 0.1 ms mean (kN/m)", "contact_ms": "contact until zero for good (ms)",
         "D1_mm": "cone D1: crack span on the impacted face (mm)", "D2_mm": "cone D2: span on the top ply's lower face (mm)",
         "broken_length_top_m": "broken-joint length, top ply (m)", "broken_length_bottom_m": "broken-joint length, bottom ply (m)",
         "damaged_area_top_mm2": "damaged area, top ply (mm^2; triangles that lost a joint)",
         "damaged_area_bottom_mm2": "damaged area, bottom ply (mm^2)",
         "broken_length_graded_m": "broken length where the mesh grades (m)",
         "broken_length_coarse_m": "broken length in the coarse mesh (m)",
         "delaminated_mode_I_mm": "delaminated length, mode I (mm)", "delaminated_mode_II_mm": "delaminated length, mode II (mm)",
         "fragments_top": "fragments, top ply", "fragments_bottom": "fragments, bottom ply",
         "crossings_top_upper": "cracks reaching the impacted face", "crossings_top_lower": "cracks reaching the top ply's lower face",
         "crossings_bottom_upper": "cracks reaching the bottom ply's upper face",
         "crossings_bottom_lower": "cracks reaching the bottom ply's lower face"}


def cached_quantities(d, h5, summ, early, late, end):
    """The early and late quantities of a case, kept in d/quantities.json with the reached end
    time and QUANTITIES_VERSION, so that a case a runner is continuing (its result open for
    writing) still reports what it had reached (None: never read and now busy). A cache of
    another version or end is read again where the result can be opened, else used as it is."""
    cache = d / "quantities.json"
    old = json.loads(cache.read_text()) if cache.exists() else None
    if old and old["end"] == end and old.get("version") == QUANTITIES_VERSION:
        return dict(early=old["early"], late=old["late"])
    try:
        q = dict(early=quantities(h5, summ, early), late=quantities(h5, summ, late) if end >= late * (1 - 1e-9) else None)
    except (BlockingIOError, OSError):
        return dict(early=old["early"], late=old["late"]) if old else None
    cache.write_text(json.dumps(dict(end=end, version=QUANTITIES_VERSION, **q)) + "\n")
    return q


def collect(out, all_cases, case_name, early, late):
    """One row per case that has finished its early stage: the case, its quantities at the early
    time and (where reached) at 5 ms, and its wall time."""
    rows = []
    for c in all_cases:
        d = out / case_name(c)
        h5, summ = d / f"{c['makeup']}.h5", d / c["makeup"] / "summary.json"
        if not summ.exists():
            continue
        end = json.loads(summ.read_text())["end_time"]
        if end < early * (1 - 1e-9):
            continue
        times = json.loads((d / "times.json").read_text()) if (d / "times.json").exists() else []
        row = dict(case=case_name(c), **c, end=end, wall_s=sum(t["wall_seconds"] for t in times),
                   wall_early_s=sum(t["wall_seconds"] for t in times if t["end"] <= early * (1 + 1e-9)))
        q = cached_quantities(d, h5, summ, early, late, end)
        if q is None:
            continue
        row.update(q)
        rows.append(row)
    return rows


def pick(rows, makeup, fine, safety, seed, stage, pn=None):
    for r in rows:
        if (r["makeup"], r["fine"], r["safety"], r["seed"], r.get("pn")) == (makeup, fine, safety, seed, pn) and r[stage]:
            return r[stage]
    return None


def row_of(rows, makeup, fine, safety, seed=0):
    """The study's row of one configuration at the scenes' contact penalty."""
    return next(r for r in rows if (r["makeup"], r["fine"], r["safety"], r["seed"]) == (makeup, fine, safety, seed)
                and not r.get("pn"))


def penalty_table(rows, makeup):
    """The contact penalty of the impactor on the top ply (a numerical parameter) at 0.5 mm,
    safety 0.8, mesh seed 0, to 0.3 ms: the scenes' 2e11 Pa and the study's softer ones."""
    runs = [(2e11, pick(rows, makeup, 0.0005, 0.8, 0, "early"))]
    runs += sorted(((r["pn"], r["early"]) for r in rows if r["makeup"] == makeup and r.get("pn")), reverse=True)
    if len(runs) < 2 or runs[0][1] is None:
        return []
    keys = ["first_break_top_us", "peak_force_kN", "impulse_Ns", "D1_mm", "broken_length_top_m", "fragments_top"]
    out = ["| impactor-top normal_penalty (Pa) | " + " | ".join(LABEL[k] for k in keys) + " |", "|---" * (len(keys) + 1) + "|"]
    for pn, q in runs:
        out.append(f"| {pn:.0e} | " + " | ".join(fmt(q.get(k)) for k in keys) + " |")
    return out


LATE_KEYS = ["dt_s", "first_break_top_us", "first_break_bottom_us", "full_peak_kN", "contact_ms", "D1_mm", "D2_mm",
             "broken_length_top_m", "broken_length_bottom_m", "delaminated_mode_I_mm", "delaminated_mode_II_mm",
             "fragments_top", "fragments_bottom", "crossings_top_upper", "crossings_top_lower",
             "crossings_bottom_upper", "crossings_bottom_lower"]


def step_bound_table(rows, variants, makeup, seeds=(0, 1, 2, 3, 4), fine=0.0005, field="bound", value="assembled",
                     names=("element bounds", "assembled"), stage="early", spread_fine=0.0005):
    """A variant of the study's base run (mesh index 0, safety 0.8) at one size to 0.3 ms against
    that run, beside the spread over the five meshes at 0.5 mm: a change inside 2 sd of that spread
    is below what one run resolves. By default the stable step measured on the assembled mesh
    (time.step_bound = "assembled") against the element bounds at 0.5 mm; `field`, `value` and
    `names` choose another variant (time.viscous = "midpoint")."""
    base = pick(rows, makeup, fine, 0.8, 0, stage)
    var = next((r for r in variants if r["makeup"] == makeup and r.get(field) == value and r["fine"] == fine
                and r[stage]), None)
    if base is None or var is None:
        return []
    q = var[stage]
    keys = LATE_KEYS if stage == "late" else [
        "dt_s", "first_break_top_us", "first_break_bottom_us", "peak_force_kN", "impulse_Ns", "D1_mm", "D2_mm",
        "broken_length_top_m", "fragments_top", "crossings_top_upper", "crossings_top_lower"]
    at = f"{spread_fine * 1e3:g} mm"
    out = [f"| quantity | {names[0]} | {names[1]} | change | {names[0]}, meshes at {at}: mean, sd | "
           f"{names[1]}, meshes at {at}: mean, sd | change / pooled sd |", "|---|---|---|---|---|---|---|"]
    own = [r for r in variants if r.get(field) == value]  # the variant's own runs
    for k in keys:
        a, b = base.get(k), q.get(k)
        # The spread over each form's own meshes; the change is measured in their pooled sd.
        cells, sds = [], []
        for series in (rows, own):
            vals = [v.get(k) for v in (pick(series, makeup, spread_fine, 0.8, m, stage) for m in seeds) if v]
            if k == "dt_s" or len(vals) < 2 or not all(isinstance(v, (int, float)) for v in vals):
                cells.append("-")
                continue
            mean = sum(vals) / len(vals)
            sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1))
            cells.append(f"{fmt(mean)}, {fmt(sd)} ({len(vals)} runs)")
            sds.append(sd)
        ratio = "-"
        pooled = math.sqrt(sum(x * x for x in sds) / len(sds)) if sds else 0.0
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and pooled > 0:
            ratio = f"{(b - a) / pooled:+.2f}"
        change = f"{b - a:+.3g}" if isinstance(a, (int, float)) and isinstance(b, (int, float)) else "-"
        out.append(f"| {LABEL.get(k, 'time step (s)')} | {fmt(a)} | {fmt(b)} | {change} | {cells[0]} | {cells[1]} | {ratio} |")
    return out


def coulomb_table(rows, variants, makeup, sizes=(0.001, 0.0005, 0.00025)):
    """The Coulomb term (fracture.shear_friction = mu in every glass) against the study's mu = 0,
    seed 0, safety 0.8, to 0.3 ms, at every size: each quantity's three values with and without
    it, and its last change (0.25 mm against 0.5 mm) as a share of the finest value."""
    var = {r["fine"]: r["early"] for r in variants if r["makeup"] == makeup and r.get("mu") and r["early"]
           and (r["safety"], r["seed"]) == (0.8, 0)}
    if not var:
        return []
    mu = next(r["mu"] for r in variants if r["makeup"] == makeup and r.get("mu"))
    keys = ["first_break_top_us", "first_break_top_contact_us", "first_break_top_lower_us", "first_break_bottom_us",
            "peak_force_kN", "impulse_Ns", "D1_mm", "D2_mm",
            "broken_length_top_m", "broken_length_bottom_m", "damaged_area_top_mm2", "fragments_top", "crossings_top_upper",
            "crossings_top_lower"]
    mm = [f"{h * 1e3:g} mm" for h in sizes]

    def last_change(vals):
        a, b = vals[-2], vals[-1]
        if not all(isinstance(v, (int, float)) for v in (a, b)):
            return "-"
        return "0 %" if a == b else (f"{abs(b - a) / abs(b) * 100:.0f} %" if b else "-")

    out = ["| quantity | mu = 0: " + ", ".join(mm) + f" | mu = {mu:g}: " + ", ".join(mm) +
           " | last change, mu = 0 | last change, mu = " + f"{mu:g} |", "|---|---|---|---|---|"]
    for k in keys:
        base = [(pick(rows, makeup, h, 0.8, 0, "early") or {}).get(k, MISSING) for h in sizes]
        with_mu = [var[h].get(k) if h in var else MISSING for h in sizes]
        out.append(f"| {LABEL[k]} | " + ", ".join(fmt(v) for v in base) + " | " + ", ".join(fmt(v) for v in with_mu) +
                   f" | {last_change(base)} | {last_change(with_mu)} |")
    return out


def shared_nodes(a, b, half=0.01):
    """Nodes within |x| < half of result a, and how many of them lie at the same place in b."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        na, nb = fa["mesh/nodes"][:], fb["mesh/nodes"][:]
    pa = {tuple(p) for p in np.round(na[np.abs(na[:, 0]) < half], 12)}
    pb = {tuple(p) for p in np.round(nb[np.abs(nb[:, 0]) < half], 12)}
    return len(pa), len(pa & pb)


def scene_change_table(rows, out, before_out, makeup, sizes=(0.001, 0.0005, 0.00025)):
    """Study v2 (the scenes now) against v1's Coulomb-term cases (the same configuration, safety
    0.8, mesh seed 0, but the former 50 mm fine zone), to 0.3 ms, at each size both have run:
    each quantity's two values, and the change in units of v2's mesh-seed sd at 0.5 mm."""
    keys = ["first_break_top_us", "first_break_top_contact_us", "first_break_top_lower_us", "first_break_bottom_us",
            "peak_force_kN", "impulse_Ns", "D1_mm", "D2_mm",
            "broken_length_top_m", "broken_length_bottom_m", "damaged_area_top_mm2", "broken_length_coarse_m", "fragments_top",
            "crossings_top_upper", "crossings_top_lower"]
    pairs, same = [], []
    for h in sizes:
        new = pick(rows, makeup, h, 0.8, 0, "early")
        old = Path(before_out) / f"{makeup}-h{round(h * 1e6)}-s0.8-m0-mu0.9"
        if new and (old / "quantities.json").exists():
            pairs.append((h, json.loads((old / "quantities.json").read_text())["early"], new))
            here = out / row_of(rows, makeup, h, 0.8)["case"] / f"{makeup}.h5"
            same.append(shared_nodes(old / f"{makeup}.h5", here))
    if not pairs:
        return []
    seeds = [x for x in (pick(rows, makeup, 0.0005, 0.8, k, "early") for k in range(5)) if x]
    table = ["| quantity | " + " | ".join(f"{h * 1e3:g} mm: 50 mm zone, 150 mm zone" for h, _, _ in pairs) +
             " | mesh-seed sd at 0.5 mm (zone 150 mm) |", "|---" * (len(pairs) + 2) + "|"]
    for k in keys:
        vals = [x.get(k) for x in seeds if isinstance(x.get(k), (int, float))]
        sd = fmt(float(np.std(vals, ddof=1))) + f" ({len(vals)} meshes)" if len(vals) >= 3 else "-"
        table.append(f"| {LABEL[k]} | " + " | ".join(f"{fmt(a.get(k))}, {fmt(b.get(k))}" for _, a, b in pairs) + f" | {sd} |")
    table += ["", "Nodes within |x| < 10 mm of the 50 mm zone's mesh that lie at the same place in the 150 mm zone's: "
              + ", ".join(f"{k} of {n} at {h * 1e3:g} mm" for (h, _, _), (n, k) in zip(pairs, same)) + "."]
    return table


class Missing:
    """A run not (yet) done, unlike None: an event that did not occur."""


MISSING = Missing()


def early_spread_fine(rows, makeup, fine):
    """The meshes whose sd measures a variant at `fine` to 0.3 ms: those at `fine` where two or
    more have run (safety 0.8), else those at 0.5 mm."""
    n = len({r["seed"] for r in rows if r["makeup"] == makeup and r["fine"] == fine and r["safety"] == 0.8 and r["early"]})
    return fine if n >= 2 else 0.0005


def late_spread_fine(rows, makeup):
    """Where a series' meshes reach 5 ms: 0.5 mm if two of them have, else 1 mm (the midpoint
    series' stage C8)."""
    n = sum(1 for r in rows if r["makeup"] == makeup and r["fine"] == 0.0005 and r["safety"] == 0.8 and r["late"])
    return 0.0005 if n >= 2 else 0.001


def default_change_table(before, after, makeup, stage="early"):
    """The beam scenes' change of 2026-12-24 as two distributions over meshes at 0.5 mm (safety
    0.8): `before` study v2's analysis (Gmsh's mesh and four moves of it, the lagged damping; its
    committed convergence.json), `after` this study's midpoint series (five triangulations). Per
    quantity: each mean and sd, the change of the mean, and that change over the pooled sd and
    over its standard error (|z| above 2 is a change one would see again)."""
    b, a = before.get(makeup, {}).get(stage), after.get(f"{makeup} midpoint", {}).get(stage)
    if not b or not a:
        return []
    out = ["| quantity | before: mean, sd (n) | now: mean, sd (n) | change of the mean | change / pooled sd | z |",
           "|---|---|---|---|---|---|"]
    for key in NUMERIC:
        if key not in b or key not in a:
            continue
        u = [v for v in b[key]["seeds"] if isinstance(v, (int, float))]
        w = [v for v in a[key]["seeds"] if isinstance(v, (int, float))]
        if len(u) < 2 or len(w) < 2:
            nb, na = len(b[key]["seeds"]), len(a[key]["seeds"])
            out.append(f"| {LABEL[key]} | occurs on {len(u)} of {nb} | occurs on {len(w)} of {na} | - | - | - |")
            continue
        mu, mw = float(np.mean(u)), float(np.mean(w))
        su, sw = float(np.std(u, ddof=1)), float(np.std(w, ddof=1))
        pooled = math.sqrt((su * su + sw * sw) / 2)
        se = math.sqrt(su * su / len(u) + sw * sw / len(w))
        rel = f"{(mw - mu) / pooled:+.2f}" if pooled > 0 else ("0" if mw == mu else "-")
        z = f"{(mw - mu) / se:+.2f}" if se > 0 else ("0" if mw == mu else "-")
        out.append(f"| {LABEL[key]} | {fmt(mu)}, {fmt(su)} ({len(u)}) | {fmt(mw)}, {fmt(sw)} ({len(w)}) | "
                   f"{mw - mu:+.3g} | {rel} | {z} |")
    return out


def fmt(v):
    if v is MISSING:
        return "-"
    if v is None:
        return "none"
    if isinstance(v, int):
        return str(v)
    a = abs(v)
    return f"{v:.3g}" if a >= 1e-3 or a == 0 else f"{v:.2e}"


def verdict(series, seeds):
    """How a quantity behaves: refinement values (coarse to fine), the mesh-seed values at 0.5 mm."""
    vals = [v for v in seeds if v is not None]
    nones = len(seeds) - len(vals)
    known = [v for v in series if v is not None]
    if nones and vals:
        return f"scatters: occurs on {len(vals)} of {len(seeds)} meshes at 0.5 mm (a probability, not a value)", None
    if len(known) < len(series):
        return f"occurs at {len(known)} of the {len(series)} sizes run", None
    if len(series) < 2:
        return "one size run so far", None
    last = known[-1] - known[-2]
    sd = float(np.std(vals, ddof=1)) if len(vals) >= 3 else None
    if last == 0:
        return ("no change with refinement" + (f" at mesh seed 0, but the meshes at 0.5 mm scatter (sd {fmt(sd)})"
                                               if sd else ""), None)
    mean = float(np.mean(vals)) if vals else None
    if sd and abs(last) <= 2 * sd:
        need = math.ceil((1.96 * sd / (0.1 * abs(mean))) ** 2) if mean else None
        return (f"last change within 2 sd of the mesh seeds: a distribution; runs for +-10 % of the mean at 95 %: "
                f"{need}"), None
    order = None
    if len(known) == 3:
        d1, d2 = known[1] - known[0], known[2] - known[1]
        if d1 * d2 > 0 and d2 != 0:
            order = math.log2(abs(d1 / d2))
    rel = abs(last) / abs(known[-1]) if known[-1] else float("inf")
    if len(known) == 2:
        return (f"one refinement so far: its change is {100 * rel:.0f} % of the finer value"
                + (", beyond 2 sd of the meshes" if sd else " (no mesh spread yet)")), None
    # Converging where each halving of the size shrinks the change by at least sqrt(2) (order 0.5):
    # below that the changes do not die out within sizes a run can reach.
    if order is not None and order >= 0.5:
        return f"converging, observed order {order:.2f}; last change {100 * rel:.0f} %", order
    if order is not None:
        return (f"not converged: the change per refinement does not shrink (observed order {order:.2f}); last "
                f"change {100 * rel:.0f} % of the finest value"), order
    return f"not converged: last change {100 * rel:.0f} % of the finest value", order


def table(rows, makeup, stage, sizes, spread_fine=0.0005):
    """The refinement series, the step change at 0.5 mm and the spread over the meshes at
    `spread_fine` (0.5 mm, or 1 mm where a series has its 5 ms meshes there)."""
    out = ["| quantity | " + " | ".join(f"{h * 1e3:g} mm" for h in sizes) + " | change per refinement | "
           f"safety 0.7 - 0.8 (at 0.5 mm) | 5 meshes at {spread_fine * 1e3:g} mm: mean, sd (min-max) | verdict |",
           "|---" * (len(sizes) + 5) + "|"]
    result = {}
    for key in NUMERIC:
        if key in ("full_peak_kN", "contact_ms") and stage == "early":
            continue
        if key in ("peak_force_kN", "impulse_Ns") and stage == "late":
            continue
        runs = [pick(rows, makeup, h, 0.8, 0, stage) for h in sizes]
        ser = [r.get(key) if r else MISSING for r in runs]
        sd_runs = [pick(rows, makeup, spread_fine, 0.8, k, stage) for k in range(5)]
        seeds = [s.get(key) for s in sd_runs if s is not None]
        a, b = pick(rows, makeup, 0.0005, 0.7, 0, stage), pick(rows, makeup, 0.0005, 0.8, 0, stage)
        num = lambda v: v is not None and v is not MISSING
        step = (a[key] - b[key]) if a and b and num(a.get(key)) and num(b.get(key)) else MISSING
        changes = [ser[i + 1] - ser[i] if num(ser[i]) and num(ser[i + 1]) else MISSING for i in range(len(ser) - 1)]
        vals = [v for v in seeds if v is not None]
        spread = (f"{fmt(float(np.mean(vals)))}, {fmt(float(np.std(vals, ddof=1)))} ({fmt(min(vals))}-{fmt(max(vals))}), "
                  f"n = {len(seeds)}" if len(vals) >= 2 else f"{len(seeds)} runs")
        done = [v for v in ser if v is not MISSING]
        text, order = verdict(done, seeds) if len(seeds) >= 3 else verdict(done, [])
        plain = lambda xs: [None if x is MISSING else x for x in xs]
        result[key] = dict(values=plain(ser), changes=plain(changes), order=order, step=None if step is MISSING else step,
                           seeds=seeds, verdict=text)
        out.append(f"| {LABEL[key]} | " + " | ".join(fmt(v) for v in ser) + " | " +
                   ", ".join(fmt(c) for c in changes) + f" | {fmt(step)} | {spread} | {text} |")
    return out, result


def order_of_breaks(q):
    t, b = q.get("first_break_top_us"), q.get("first_break_bottom_us")
    if t is None and b is None:
        return "neither"
    if b is None or (t is not None and t < b):
        return "top first"
    return "bottom first"


def runs_table(rows):
    out = ["| run | fine zone | safety | mesh seed | reached (ms) | wall (s, 1 thread) | cracking order at the end |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        q = r["late"] or r["early"]
        out.append(f"| {r['case']} | {r['fine'] * 1e3:g} mm | {r['safety']:g} | {r.get('mesh_seed', r['seed'])} | {r['end'] * 1e3:.3g} | "
                   f"{r['wall_s']:.0f} | {order_of_breaks(q)} |")
    return out


def before_after(rows, before, makeup, late):
    """The study's 1 mm run (seed 0, safety 0.8) against an earlier 1 mm run of the same make-up,
    both measured here the same way."""
    p, h5 = before / makeup / "summary.json", before / f"{makeup}.h5"
    new = next((r for r in rows if (r["makeup"], r["fine"], r["safety"], r["seed"]) == (makeup, 0.001, 0.8, 0)
                and not r.get("pn") and r["late"]), None)
    if not p.exists() or not h5.exists() or not new:
        return []
    old_s = json.loads(p.read_text())
    if abs(old_s["end_time"] - late) > 1e-6 or abs(old_s["run"]["fine_size"] - 0.001) > 1e-9:
        return []
    old = quantities(h5, p, late)
    q = new["late"]
    lines = ["| 1 mm, safety 0.8, to 5 ms | before (10 E everywhere, fine zone 25 mm) | now |", "|---|---|---|"]
    for key in ("first_break_top_us", "first_break_bottom_us", "contact_ms", "full_peak_kN", "D1_mm", "D2_mm",
                "broken_length_top_m", "broken_length_bottom_m", "delaminated_mode_I_mm", "delaminated_mode_II_mm",
                "fragments_top", "fragments_bottom"):
        lines.append(f"| {LABEL[key]} | {fmt(old.get(key))} | {fmt(q.get(key))} |")
    lines.append(f"| time step (s) | {fmt(old_s['run']['dt'])} | {fmt(q.get('dt_s'))} |")
    return lines


MESHES_V2 = "the mesh seeds (0: Gmsh's mesh, 1-4: interior nodes moved at random)"


def midpoint_sections(rows_mid, analysis, early, late):
    """The midpoint series' tables (its sizes, safeties and own meshes), its analysis into `analysis`."""
    if not any(r["early"] for r in rows_mid):
        return []
    md = ["## The same study with the viscous term at the central velocity (time.viscous = \"midpoint\")", "",
          "Its refinement series (safety 0.8, the base mesh), its step pair and its own meshes at 0.5 mm, read as "
          "the lagged series is; its own frozen binary `frozen-midpoint`. A configuration not run shows -.", ""]
    for mk in sorted({r["makeup"] for r in rows_mid}):
        for stage, when, sizes in (("early", early, [0.001, 0.0005, 0.00025]), ("late", late, [0.001, 0.0005])):
            if any(r["makeup"] == mk and r[stage] for r in rows_mid):
                at = late_spread_fine(rows_mid, mk) if stage == "late" else 0.0005
                lines, res = table(rows_mid, mk, stage, sizes, spread_fine=at)
                analysis.setdefault(f"{mk} midpoint", {})[stage] = res
                md += [f"### {mk} with the midpoint form, at {when * 1e3:g} ms", ""] + lines + [""]
    return md


def midpoint_variant(r):
    """A run of a variant of the midpoint series (stages A10, A11, C9, A13): the pre-peak share, the
    assembled step bound, the fine zone over the whole beam or subcycling on top of time.viscous =
    "midpoint"."""
    return r.get("viscous") == "midpoint" and bool(r.get("share") or r.get("bound") or r.get("span") or r.get("sub"))


# The midpoint series' variants: (title, what it changes, test on a run).
MIDPOINT_VARIANTS = [
    ("the exact energy's pre-peak share 0.9 (stage A10)",
     "`fracture.pre_peak_share = 0.9` in every glass (README, \"Exact fracture energy at every joint\") lets a joint "
     "work that share of G before its peak, so a raised penalty (which goes as 1 / share) is 1.8 times lower and the "
     "step longer",
     lambda r: r.get("share") == 0.9 and not r.get("bound")),
    ("the stable step of the assembled mesh (stage A11)",
     "`time.step_bound = \"assembled\"` (README, \"The stable step of the assembled mesh\") takes the step the "
     "power iteration measures on the assembled mesh instead of the element bounds",
     lambda r: r.get("bound") == "assembled" and not r.get("share")),
    ("both: the pre-peak share 0.9 and the assembled step (stage A11)",
     "the two levers above together",
     lambda r: r.get("bound") == "assembled" and r.get("share") == 0.9),
    ("the fine zone over the whole beam (stage C9)",
     "the refine boxes of the ANG and HSG plies and of the PVB run over the whole beam (|x| < 500 mm; "
     "`whole_beam_bodies` in tools/lg_beam_scenes.py, the scenes' zones since 2026-12-25) instead of the study's "
     "|x| < 150 mm graded to the 3 mm coarse size over 40 mm, so no crack of those plies meets the coarse mesh",
     lambda r: bool(r.get("span"))),
    ("subcycling by power-of-two levels (stages A13, B13)",
     "`time.subcycling = 3` (README, \"Subcycling\"; engine/core/subcycling.h) lets a triangle whose stable limit is "
     "at least 2^k times the step's step 2^k dt (k at most 3): its nodes' velocities are updated, and it and its "
     "joints evaluated, every 2^k steps, every position moving every step; contact pairs every step. Its runs use "
     "their own frozen copy (`frozen-subcycling`: the midpoint copy's scenes, lg-impact of a revision with the key)",
     lambda r: bool(r.get("sub"))),
]


def midpoint_variant_sections(rows_mid, rows_var, early, late=5e-3, page=None):
    """Each variant of the midpoint series against its base run (the scenes' form) at the same size
    and mesh, the change in units of the midpoint meshes' sd at 0.5 mm; where a variant's run has
    reached 5 ms (stages B11, C9), against the base run there in units of the sd of the meshes that
    have (late_spread_fine). A variant without runs keeps its section of the earlier `page`."""
    md = []
    for title, what, test in MIDPOINT_VARIANTS:
        runs = [r for r in rows_var if test(r)]
        if not runs:
            md += kept_sections(page, f"## The midpoint series with {title}") if page else []
            continue
        md += [f"## The midpoint series with {title}", "",
               what + ". Each table: the midpoint series' base run (the scenes' configuration) against the variant "
               "on the same mesh and size, the last column in units of the sd over the midpoint series' meshes at "
               "its size where two or more of them have run, else at 0.5 mm (each table says which; the variant has no "
               "meshes of its own)." + ("" if "frozen-subcycling" in what else " Same frozen binary (`frozen-midpoint`)."),
               ""]
        have = len(md)
        for mk in sorted({r["makeup"] for r in runs}):
            for h in sorted({r["fine"] for r in runs if r["makeup"] == mk}, reverse=True):
                at = early_spread_fine(rows_mid, mk, h)
                t = step_bound_table(rows_mid, runs, mk, fine=h, field="viscous", value="midpoint",
                                     names=("the scenes", "variant"), spread_fine=at)
                if t:
                    md += [f"### {mk} at {h * 1e3:g} mm, to {early * 1e3:g} ms (the sd of the meshes at "
                           f"{at * 1e3:g} mm)", ""] + t + [""]
                at = late_spread_fine(rows_mid, mk)
                t = step_bound_table(rows_mid, runs, mk, fine=h, field="viscous", value="midpoint",
                                     names=("the scenes", "variant"), stage="late", spread_fine=at)
                if t:
                    md += [f"### {mk} at {h * 1e3:g} mm, to {late * 1e3:g} ms (the sd of the meshes at "
                           f"{at * 1e3:g} mm)", ""] + t + [""]
        md += kept_tables(page, f"## The midpoint series with {title}", md[have:]) if page else []
    return md


KEPT_TABLE = "*Kept as an earlier generation of this page wrote it: this table's runs are gone.*"


def table_key(heading):
    """A variant table's heading without its note on the meshes' sd: "### MK at H mm, to T ms"."""
    return heading.split(" (the sd")[0]


def kept_tables(page, section, now):
    """The tables ("### " subsections) of the earlier page's `section` that the lines `now` do not
    give again (their runs gone), verbatim, each marked KEPT_TABLE once."""
    made = {table_key(ln) for ln in now if ln.startswith("### ")}
    out, keep = [], False
    for line in kept_sections(page, section):
        if line.startswith("### "):
            keep = table_key(line) not in made
            if keep:
                out += [line, "", KEPT_TABLE, ""]
            continue
        if line.startswith("## ") or not keep or line in (KEPT, KEPT_TABLE) or (line == "" and out[-1] == ""):
            continue
        out.append(line)
    return out


def default_change_sections(doc, analysis, early):
    """The scenes before 2026-12-24 (study v2's committed analysis) against the midpoint series."""
    v2 = doc / "convergence.json"
    if not v2.exists():
        return []
    before = json.loads(v2.read_text())
    md = []
    for mk in sorted(before):
        t = default_change_table(before, analysis, mk)
        if t:
            md += [f"## {mk}: the beam scenes before 2026-12-24 against the scenes now, at 0.5 mm to {early * 1e3:g} ms",
                   "", "Since 2026-12-24 the beam scenes put the plies and the PVB on the Delaunay mesh (seed 1) and "
                   "take the glass damping at the central velocity. Before: study v2's five meshes (Gmsh's and four "
                   "moves of it, the lagged damping; from its committed `convergence.json`, its runs being gone). "
                   "Now: this study's midpoint series, seeds 1-5 (seed 1 is the scenes' own mesh). z is the change "
                   "of the mean over its standard error.", ""] + t + [""]
    return md


def variant_sections(rows, variants, rows_mid, mk, out, before, early, late, study):
    """One make-up's variant tables of the lagged series: the assembled step, the viscous term, the
    Coulomb term, the contact penalty, the scenes' change (v2) and the earlier 1 mm run."""
    md = []
    sb = step_bound_table(rows, variants, mk)
    if sb:
        md += [f"### {mk}: the stable step measured on the assembled mesh, at 0.5 mm to {early * 1e3:g} ms", "",
               "`time.step_bound = \"assembled\"` (engine/core/assembled_step.h) takes a longer step than the "
               "element bounds; the last column is the change in units of the sd over the meshes at 0.5 mm (pooled "
               "over both forms where each has its own meshes).", ""]
        md += sb + [""]
    for h, stage, when in ((0.001, "early", early), (0.0005, "early", early), (0.001, "late", late)):
        at = late_spread_fine(rows_mid, mk) if stage == "late" else 0.0005
        vt = step_bound_table(rows, variants, mk, fine=h, field="viscous", value="midpoint",
                              names=("lagged", "midpoint"), stage=stage, spread_fine=at)
        if vt:
            md += [f"### {mk}: the viscous term at the central velocity, at {h * 1e3:g} mm to {when * 1e3:g} ms",
                   "", "`time.viscous = \"midpoint\"` (systems/internal_force/viscous_midpoint.h) takes the "
                   "glass damping at the central velocity and the undamped step; the last column is the change "
                   f"in units of the sd over the meshes at {at * 1e3:g} mm (to {when * 1e3:g} ms), pooled over both forms' "
                   "own meshes where each has them. These cases ran with their own frozen "
                   "binary (`frozen-midpoint`, revision "
                   + ((out / "frozen-midpoint" / "revision.txt").read_text().strip()
                      if (out / "frozen-midpoint" / "revision.txt").exists() else "-") + ").", ""] + vt + [""]
    ct = coulomb_table(rows, variants, mk)
    if ct:
        md += [f"### {mk}: the Coulomb term at every size, to {early * 1e3:g} ms", "",
               "`fracture.shear_friction` (README, \"Shear strength under pressure\") gives a joint in compression "
               "the shear strength f_s + mu |sigma|. The question: does the top ply's crushing under the impactor, "
               "which grows under refinement without it, converge with it? (Runs of the study's stage A5, "
               "their own frozen binary `frozen-coulomb`.)", ""] + ct + [""]
    pt = penalty_table(rows, mk)
    if pt:
        md += [f"### {mk}: the contact penalty at 0.5 mm, to {early * 1e3:g} ms", "",
               "The impactor's contact penalty on the top ply is a numerical parameter; a converged answer does "
               "not depend on it.", ""] + pt + [""]
    sc = scene_change_table(rows, out, out.parent / "convergence", mk) if study == "v2" else []
    if sc:
        md += [f"### {mk}: what the scenes' change did, to {early * 1e3:g} ms", "",
               "The same configuration in study v1 with the Coulomb term (its stage A5, `--set` mu = 0.9, "
               "the former fine zone |x| < 50 mm) and here (the scenes' |x| < 150 mm): the zone is the only "
               "difference in the scene. Gmsh meshes the centre anew when the zone changes (the count below the "
               "table), so the change is a change of mesh as well as of zone; the mesh seeds' sd (last column) "
               "is the yardstick.",
               ""] + sc + [""]
    ba = before_after(rows, before, mk, late) if before else []
    if ba:
        md += [f"### {mk}: this round's 1 mm run against the earlier 1 mm run", "",
               "The exact fracture energy (raised joint penalties, README) and the wider fine zone change "
               "the beam's results; the earlier run is the one the committed `docs/results/" + mk + "` report "
               "was made from (results/lg-beam), both measured here alike.", ""] + ba + [""]
    return md


KEPT = ("*Kept as an earlier generation of this page wrote it: its runs are neither in the study's folder nor in "
        "its store (`runs/`, README).*")


def kept_sections(page, prefix):
    """The sections of an earlier page whose headings start with `prefix` (each to the next "## "),
    verbatim, each marked KEPT once: a page generated without those runs keeps what they gave."""
    if not page.exists():
        return []
    out, keep, marked = [], False, False
    for line in page.read_text().splitlines():
        if line.startswith("## "):
            keep = line.startswith(prefix)
            if keep:
                out += [line, "", KEPT]
                marked = True
            continue
        if not keep or (marked and line in ("", KEPT)):  # the mark and the blank lines around it, once
            continue
        marked = False
        if out[-1] == KEPT:
            out.append("")
        out.append(line)
    return out


def runs_reported(page):
    """(runs at 0.3 ms, runs at 5 ms) that a report written by write() gives, or None."""
    m = re.search(r"(\d+) of \d+ runs have reached 0\.3 ms; (\d+) of \d+ planned\s+have reached 5 ms",
                  page.read_text() if page.exists() else "")
    return (int(m.group(1)), int(m.group(2))) if m else None


def write(out, doc, all_cases, case_name, early, late, before=None, name="convergence", intro="", study="v2",
          seeds=(0, 1, 2, 3, 4), meshes=MESHES_V2, force=False):
    """The report. `seeds` are the study's mesh seeds, its base mesh first: the tables index them
    0-4 in that order (row["seed"]; row["mesh_seed"] keeps the seed itself)."""
    rows = collect(out, all_cases, case_name, early, late)
    if not rows:  # the runs stay on the machine that ran them: keep the committed report
        print(f"no runs in {out}; {doc / (name + '.md')} is left as it is")
        return 1
    had = runs_reported(doc / (name + ".md"))
    now = (len(rows), sum(1 for r in rows if r["late"]))
    if had and (now[0] < had[0] or now[1] < had[1]) and not force:
        print(f"{out} has {now[0]} runs at 0.3 ms and {now[1]} at 5 ms, fewer than the {had[0]} and {had[1]} "
              f"{doc / (name + '.md')} reports (runs lost, or not copied back from runs/): it is left as it is "
              "(--force writes it from these)")
        return 1
    for r in rows:
        r["mesh_seed"] = r["seed"]
        r["seed"] = list(seeds).index(r["seed"])
    # The midpoint series' variants (stages A10, A11) are tabulated against that series only; no
    # other table sees them.
    rows_midvar = [r for r in rows if midpoint_variant(r)]
    every_with_variants = rows
    rows = [r for r in rows if not midpoint_variant(r)]
    # The step bound's and the damping form's runs are set apart: every other table is made of
    # the element bounds' runs with the lagged damping.
    variants = [r for r in rows if r.get("bound") or r.get("mu") or r.get("viscous")]
    every = rows
    rows = [r for r in rows if not r.get("bound") and not r.get("mu") and not r.get("viscous")]
    # The Coulomb term's own series (the same configurations), tabulated as the mu = 0 series is.
    rows_mu = [r for r in variants if r.get("mu") and not r.get("bound")]
    # The viscous term at the central velocity's series.
    rows_mid = [r for r in variants if r.get("viscous") == "midpoint" and not r.get("bound") and not r.get("mu")]
    doc.mkdir(parents=True, exist_ok=True)
    flat = []
    for r in every_with_variants:  # every run, the midpoint series' variants too (tools/convergence_recover.py)
        for stage in ("early", "late"):
            if r[stage]:
                flat.append(dict(case=r["case"], stage=stage, wall_s=round(r["wall_s"], 1), **r[stage]))
    if flat:
        keys = list(dict.fromkeys(k for f in flat for k in f))
        with open(doc / f"{name}.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader()
            w.writerows(flat)
    md = ["# Convergence of the beam (issue 27)" + (f", study {study}" if study != "v2" else ""), "", intro, "",
          f"Generated by `/usr/bin/python3 tools/convergence.py report --study {study}` from the runs of "
          f"`/usr/bin/python3 tools/convergence.py run --study {study}` (each through `lg-impact` on one thread, two at "
          "once, on the shared 2-core machine). Every number below is read from those runs; per-run values in "
          f"`{name}.csv`, the analysis in `{name}.json`.", "",
          f"{len(every_with_variants)} of {len(all_cases)} runs have reached 0.3 ms; "
          f"{sum(1 for r in every_with_variants if r['late'])} of {sum(1 for c in all_cases if c['late'])} planned "
          "have reached 5 ms (every series and variant). "
          "Runs not yet finished are continued by running the study again."
          + (f" The runs use the study's own copy of `lg-impact` and the scenes, frozen at revision "
             f"{(out / 'frozen' / 'revision.txt').read_text().strip()}." if (out / "frozen" / "revision.txt").exists()
             else ""), "",
          "How to read: *change per refinement* is q(0.5 mm) - q(1 mm), then q(0.25 mm) - q(0.5 mm); the *observed "
          f"order* is log2 of their ratio where both have the same sign; {meshes} give the spread at 0.5 mm, "
          "the error floor: a change below 2 sd of "
          "it is not resolved by any one run, and the quantity is reported as a distribution with the number "
          "of runs that gives its mean to +-10 % at 95 % (n = (1.96 sd / 0.1 mean)^2). The raw peak is the "
          "largest of a run's samples (one every 0.25 us), not of its steps: for three FTG-ANG ensemble members "
          "at 1 mm the largest sample over the phases such a sampling can have spans 364-383, 366-388 and 373-394 "
          "kN/m (README, \"The ensembles v10\"); how much the sampling moves this study's rows is not measured. "
          "Results since 2026-12-25 also keep the largest over every step (README, \"Output\").", ""]
    analysis = {}
    for mk in sorted({r["makeup"] for r in rows}):
        analysis[mk] = {}
        for stage, when, sizes in (("early", early, [0.001, 0.0005, 0.00025]), ("late", late, [0.001, 0.0005])):
            if not any(r["makeup"] == mk and r[stage] for r in rows):
                continue
            lines, res = table(rows, mk, stage, sizes)
            analysis[mk][stage] = res
            md += [f"## {mk}, at {when * 1e3:g} ms", ""] + lines + [""]
        md += variant_sections(rows, variants, rows_mid, mk, out, before, early, late, study)
    # The viscous term at the central velocity as its own series, tabulated as the lagged series is.
    md += midpoint_sections(rows_mid, analysis, early, late)
    md += midpoint_variant_sections(rows_mid, rows_midvar, early, page=doc / f"{name}.md")
    mus = sorted({r["mu"] for r in rows_mu})
    for mu in mus:
        md += [f"## The same study with the Coulomb term (fracture.shear_friction = {mu:g} in every glass)", "",
               "The same configurations, each with the shear strength of a joint in compression raised to "
               "f_s + mu |sigma| (README, \"Shear strength under pressure\"); their own frozen binary "
               "`frozen-coulomb`. A configuration not yet run shows -.", ""]
        for mk in sorted({r["makeup"] for r in rows_mu}):
            for stage, when, sizes in (("early", early, [0.001, 0.0005, 0.00025]), ("late", late, [0.001, 0.0005])):
                if any(r["makeup"] == mk and r[stage] for r in rows_mu):
                    lines, res = table([r for r in rows_mu if r["mu"] == mu], mk, stage, sizes)
                    analysis.setdefault(f"{mk} mu {mu:g}", {})[stage] = res
                    md += [f"### {mk} with mu = {mu:g}, at {when * 1e3:g} ms", ""] + lines + [""]
    tp = out / "timing.json"
    timing = json.loads(tp.read_text())["rows"] if tp.exists() else []
    md += ["## What accuracy costs", "",
           "Each configuration against the finest, smallest-step run of the study, with the spread over the five "
           "meshes at 0.5 mm as the floor: an error below the floor is not resolved by one run. Wall seconds are "
           "the study's, one thread each with a second run beside it on the shared 2-core machine; those on 2 "
           "threads alone (`tools/convergence.py time`) ran the study's own scenes"
           + (" with mu = 0; the Coulomb term's tables reuse them (the step does not depend on mu)." if mus else "."), ""]
    md += cost_sections(rows, timing, doc, early, late, "", name)
    md += cost_sections(rows_mid, timing, doc, early, late, " with the midpoint form", name)
    for mu in mus:
        md += cost_sections([r for r in rows_mu if r["mu"] == mu], timing, doc, early, late, f" with mu = {mu:g}", name)
    if study == "v3":
        md += default_change_sections(doc, analysis, early)
    md += ["## The runs", ""] + runs_table(every_with_variants) + [""]
    (doc / f"{name}.md").write_text("\n".join(md) + "\n")
    (doc / f"{name}.json").write_text(json.dumps(analysis, indent=1, default=str) + "\n")
    print(f"wrote {doc / (name + '.md')} ({len(rows)} runs)")
    if study in ("v2", "v3"):
        import accuracy_page
        rev = out / "frozen" / "revision.txt"
        accuracy_page.write_page(rows, timing, doc, early, late, rev.read_text().strip() if rev.exists() else "-",
                                 refinement_note(rows), study=study,
                                 **({} if study == "v2" else dict(meshes=meshes,
                                                                  extra=[(" with the midpoint form", rows_mid)])))
    return 0


def refinement_note(rows):
    """Whether the study's reference can be called converged: how many sizes it has run."""
    sizes = sorted({r["fine"] for r in rows if r["seed"] == 0 and r["early"]}, reverse=True)
    text = ", ".join(f"{h * 1e3:g}" for h in sizes)
    if len(sizes) < 3:
        return (f"The reference is not shown converged: the study has run {len(sizes)} sizes ({text} mm), one "
                "refinement, so its change per refinement has no observed order yet (the 0.25 mm runs are its "
                "stage A2); an error below the floor says only that the cheaper configuration agrees with it.")
    return (f"The study has run {len(sizes)} sizes ({text} mm); each quantity's verdict (converging with an observed "
            "order, or a distribution) is in `convergence.md`.")


def cost_sections(rows, timing, doc, early, late, tag, name):
    """What accuracy costs for one series (rows of one model): per make-up and stage the cost
    table, its figure, the cheapest adequate configuration per key quantity and the cracking order."""
    md = []
    slug = tag.strip().replace(" = ", "").replace(" ", "-")
    for mk in sorted({r["makeup"] for r in rows}):
        for stage, when in (("early", early), ("late", late)):
            t = cost_table(rows, mk, stage, timing)
            if t:
                md += [f"### {mk}{tag}, at {when * 1e3:g} ms", ""] + t + [""]
                png = f"{name}-cost-{mk}-{stage}{'-' + slug if slug else ''}.png"
                if cost_figure(rows, timing, mk, stage, doc / png):
                    md += [f"![{png}]({png})", ""]
            for key in ("contact_ms", "first_break_top_us", "first_break_top_lower_us", "first_break_bottom_us"):
                line = answer(rows, timing, mk, stage, key)
                if line:
                    md += [f"- {mk}{tag} by {when * 1e3:g} ms, {line}."]
            a = order_answer(rows, mk, stage)
            if a:
                md += [f"Cracking order of {mk}{tag} by {when * 1e3:g} ms over the meshes at 0.5 mm:", ""] + a + [""]
    return md


def wilson(k, n, z=1.96):
    """The 95 % Wilson interval of a proportion k / n (the tools' one; lg_ensembles takes it with
    its own z)."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    # 0 and 1 exactly at k = 0 and k = n (the closed form; c - h rounds to 2.8e-17 for 0 of 11).
    return (0.0 if k == 0 else max(0.0, c - h), 1.0 if k == n else min(1.0, c + h))


COST_KEYS = ["first_break_top_us", "first_break_top_lower_us", "first_break_bottom_us", "contact_ms", "peak_force_kN", "impulse_Ns", "D1_mm",
             "broken_length_top_m", "fragments_top"]


def rel_error(v, ref):
    if v is None or ref is None:
        return "same (none)" if v is None and ref is None else "differs (none in one)"
    if ref == 0:
        return "0" if v == 0 else "ref 0"
    return f"{100 * abs(v - ref) / abs(ref):.0f} %"


def alone_seconds(timing, r, stage):
    """Wall seconds on 2 threads with nothing else running: measured to 0.3 ms (tools/convergence.py
    time); to 5 ms estimated as that times the study's own ratio of its 5 ms and 0.3 ms walls."""
    t = next((t for t in timing if (t["makeup"], t["fine"], t["safety"], t.get("viscous"))
              == (r["makeup"], r["fine"], r["safety"], r.get("viscous")) and t["rc"] == 0), None)
    if not t:
        return "-"
    if stage == "early":
        return f"{t['wall_seconds']:.0f}"
    if not r["wall_early_s"]:
        return "-"
    return f"~{t['wall_seconds'] * r['wall_s'] / r['wall_early_s']:.0f}"


def configurations(rows, makeup, stage):
    """The refinement and step series of a make-up that reached `stage` (mesh seed 0, the scenes'
    contact penalty), cheapest first (coarse mesh, then large step): the last is the reference."""
    cfg = {(r["fine"], r["safety"]) for r in rows if r["makeup"] == makeup and r["seed"] == 0 and not r.get("pn") and r[stage]}
    return sorted(cfg, key=lambda c: (-c[0], -c[1]))


def cost_table(rows, makeup, stage, timing=()):
    """Each configuration of the refinement and step series against the finest, smallest-step
    run of the stage, beside the mesh-seed floor at 0.5 mm; wall seconds on one thread in the
    study and on two threads alone."""
    cfg = configurations(rows, makeup, stage)
    if len(cfg) < 2:
        return []
    ref_cfg = cfg[-1]
    ref = pick(rows, makeup, ref_cfg[0], ref_cfg[1], 0, stage)
    keys = [k for k in COST_KEYS if k in ref]
    seeds = [pick(rows, makeup, 0.0005, 0.8, k, stage) for k in range(5)]
    seeds = [s for s in seeds if s]
    out = [f"Reference: {ref_cfg[0] * 1e3:g} mm at safety {ref_cfg[1]:g}, order {order_of_breaks(ref)}.", "",
           "| fine zone, safety | wall (s, 1 thread, study) | wall (s, 2 threads alone) | cracking order | "
           + " | ".join(LABEL[k] for k in keys) + " |",
           "|---" * (len(keys) + 4) + "|"]
    for h, s in cfg[:-1]:
        q = pick(rows, makeup, h, s, 0, stage)
        r = row_of(rows, makeup, h, s)
        wall = r["wall_early_s"] if stage == "early" else r["wall_s"]
        out.append(f"| {h * 1e3:g} mm, {s:g} | {f'{wall:.0f}' if wall else '-'} | {alone_seconds(timing, r, stage)} | {order_of_breaks(q)} | " +
                   " | ".join(rel_error(q.get(k), ref.get(k)) for k in keys) + " |")
    if len(seeds) >= 3:
        cells = []
        for k in keys:
            v = [s.get(k) for s in seeds if s.get(k) is not None]
            cells.append(f"{100 * np.std(v, ddof=1) / abs(np.mean(v)):.0f} %" if len(v) >= 3 and np.mean(v) else
                         f"{len(v)} of {len(seeds)} occur")
        orders = [order_of_breaks(s) for s in seeds]
        out.append(f"| mesh-seed floor (sd / mean at 0.5 mm, {len(seeds)} meshes) | - | - | "
                   + ", ".join(f"{o}: {orders.count(o)}" for o in sorted(set(orders))) + " | " + " | ".join(cells) + " |")
    return out


def order_answer(rows, makeup, stage):
    """The cracking order over the meshes at 0.5 mm as a probability, and what a stated confidence needs."""
    seeds = [pick(rows, makeup, 0.0005, 0.8, k, stage) for k in range(5)]
    seeds = [s for s in seeds if s]
    if len(seeds) < 2:
        return []
    orders = [order_of_breaks(s) for s in seeds]
    lines = []
    for o in sorted(set(orders)):
        k, n = orders.count(o), len(orders)
        lo, hi = wilson(k, n)
        p = k / n
        need = math.ceil(1.96 ** 2 * max(p * (1 - p), 0.05) / 0.1 ** 2)
        lines.append(f"- {o}: {k} of {n} meshes, 95 % Wilson interval {lo:.2f}-{hi:.2f}; about {need} runs give the "
                     "probability to +-0.10 at 95 % (n = 1.96^2 p (1 - p) / 0.1^2, with p (1 - p) at least 0.05 "
                     "where every mesh agreed).")
    return lines


def cost_figure(rows, timing, makeup, stage, path):
    """Error against wall time (2 threads alone, or the study's where not measured) of each
    configuration for the key quantities, the mesh-seed spread drawn as the floor."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cfg = configurations(rows, makeup, stage)
    if len(cfg) < 2:
        return False
    ref = pick(rows, makeup, cfg[-1][0], cfg[-1][1], 0, stage)
    seeds = [s for s in (pick(rows, makeup, 0.0005, 0.8, k, stage) for k in range(5)) if s]
    keys = [k for k in ("first_break_top_us", "contact_ms", "impulse_Ns", "broken_length_top_m", "D1_mm")
            if k in ref and ref[k]]
    fig, axes = plt.subplots(1, len(keys), figsize=(3.2 * len(keys), 3.2), squeeze=False)
    for ax, k in zip(axes[0], keys):
        for h, s in cfg[:-1]:
            r = row_of(rows, makeup, h, s)
            q = r[stage].get(k)
            t = alone_seconds(timing, r, stage)
            sec = float(t.lstrip("~")) if t != "-" else r["wall_s"]
            if q is None:
                continue
            ax.plot(sec, 100 * abs(q - ref[k]) / abs(ref[k]), "o", color="C0" if s == 0.8 else "C1")
            ax.annotate(f"{h * 1e3:g} mm, {s:g}", (sec, 100 * abs(q - ref[k]) / abs(ref[k])), fontsize=7)
        v = [x.get(k) for x in seeds if x.get(k) is not None]
        if len(v) >= 3 and np.mean(v):
            ax.axhspan(0, 100 * np.std(v, ddof=1) / abs(np.mean(v)), color="0.85", label="mesh-seed sd")
            ax.legend(fontsize=7)
        ax.set_xscale("log")
        ax.set_title(LABEL[k], fontsize=8)
        ax.set_xlabel("wall (s)")
        ax.set_ylabel("error against the reference (%)")
    fig.suptitle(f"{makeup} at {'0.3' if stage == 'early' else '5'} ms: reference {cfg[-1][0] * 1e3:g} mm, "
                 f"safety {cfg[-1][1]:g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def answer(rows, timing, makeup, stage, key):
    """The cheapest configuration whose error in `key` against the reference lies within 2 sd
    of the mesh seeds, and the runs of it that give the mean to +-10 % at 95 %."""
    cfg = configurations(rows, makeup, stage)
    seeds = [s.get(key) for s in (pick(rows, makeup, 0.0005, 0.8, k, stage) for k in range(5)) if s]
    seeds = [v for v in seeds if v is not None]
    if len(cfg) < 2 or len(seeds) < 3:
        return None
    ref = pick(rows, makeup, cfg[-1][0], cfg[-1][1], 0, stage).get(key)
    sd, mean = float(np.std(seeds, ddof=1)), float(np.mean(seeds))
    if ref is None or not mean:
        return None
    for h, s in cfg[:-1]:
        r = row_of(rows, makeup, h, s)
        q = r[stage].get(key)
        if q is not None and abs(q - ref) <= 2 * sd:
            n = max(1, math.ceil((1.96 * sd / (0.1 * abs(mean))) ** 2))
            t = alone_seconds(timing, r, stage)
            return (f"{LABEL[key]}: {h * 1e3:g} mm at safety {s:g} lies within 2 sd of the mesh seeds of the reference "
                    f"({fmt(q)} against {fmt(ref)}, sd {fmt(sd)}); {n} runs give the mean to +-10 % at 95 %"
                    + (f", {t} s each on 2 threads alone" if t != "-" else ""))
    return (f"{LABEL[key]}: no configuration short of the reference ({cfg[-1][0] * 1e3:g} mm at safety "
            f"{cfg[-1][1]:g}) lies within 2 sd of the mesh seeds")
