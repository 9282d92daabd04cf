#!/usr/bin/python3
"""docs/results/ensembles.md (or NAME.md) from lg-impact --members runs: per make-up the probability that the
bottom ply breaks first (with its 95 % Wilson interval), the distributions of the first breaks,
the first contact episode, the peak force and the fragments (histograms), beside the
deterministic run of the same scene without the drawn strengths (DIR/deterministic/<MAKEUP>-rs)
and the seed's experiments.

Usage: /usr/bin/python3 tools/lg_ensembles.py [DIR] [--out docs/results] [--name ensembles]
  DIR: the lg-impact --out-dir of the ensembles (default results/lg-ensembles)
  --name: the page OUT/NAME.md and its pictures' folder OUT/NAME/ (default ensembles)
"""
import csv
import json
import math
import os
import re
import shutil
import statistics
import sys
import tomllib

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The seed's experiments (section 3.2.3, Figs 12-13): three specimens per make-up.
SEED = {
    "FTG-ANG": "bottom (ANG) ply first in all three specimens; contact until 2.39 ms",
    "FTG-FTG": "1st specimen top ply first (plateau near 50 %, contact until 2.04 ms), 2nd bottom ply first "
               "(contact 0.83 ms)",
    "ANG-FTG": "not stated per specimen; the 2nd shows the plateau of a top-first sequence",
    "HSG-FTG": "the 1st specimen breaks its bottom ply first",
    "FTG-HSG": "not stated per specimen",
    "HSG-HSG": "not stated per specimen",
}
# The seed's measured contact durations (ms from first contact), where it states them.
SEED_CONTACT_MS = {"FTG-ANG": [2.39], "FTG-FTG": [2.04, 0.83]}
# The seed's specimens whose first broken ply it states: (bottom first, stated).
SEED_COUNTS = {"FTG-ANG": (3, 3), "FTG-FTG": (1, 2), "HSG-FTG": (1, 1)}
QUANTITIES = [("first_break_top_ms", "first break, top ply (ms)"), ("first_break_bottom_ms", "first break, bottom ply (ms)"),
              ("first_episode_ms", "first contact episode (ms)"), ("peak_force_kN_per_m", "peak force (kN/m)"),
              ("fragments_top", "fragments, top ply"), ("fragments_bottom", "fragments, bottom ply")]


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
PLY_HALF_MM = 4.0  # half the beam's 8 mm glass ply (tools/lg_beam_scenes.py), mm
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..")) + "/"  # stripped from the paths a page shows
import crack_zones  # noqa: E402  (band: the top ply's crack along its lower face)
import core_initiation  # noqa: E402  (a ply's first broken joint)
import lg_report  # noqa: E402  (scene_drift_of: the banner of a run made with an earlier scene)
import lg_beam_scenes  # noqa: E402  (L: a fine half-width of half the beam is the whole beam)
import convergence_report  # noqa: E402  (wilson: the tools' one interval)


def read_rows(path):
    with open(path) as f:
        return [r for r in csv.DictReader(f)]


def values(rows, key):
    out = []
    for r in rows:
        if r["status"] == "done" and r[key] != "":
            out.append(float(r[key]))
    return out


def histograms(makeup, rows, det, out_png):
    fig, axes = plt.subplots(2, 3, figsize=(11, 6))
    for ax, (key, label) in zip(axes.flat, QUANTITIES):
        v = values(rows, key)
        if v:
            ax.hist(v, bins=max(3, min(12, len(v))), color="#4a7ab5", edgecolor="black")
        if det is not None and det.get(key) is not None and math.isfinite(det[key]):
            ax.axvline(det[key], color="#c0392b", linewidth=2, label="deterministic")
            ax.legend(fontsize=7)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel("members", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"{makeup}: {len(values(rows, 'peak_force_kN_per_m'))} members", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=90)
    plt.close(fig)


def deterministic(dirname, makeup):
    """The same quantities from the deterministic -rs run's summary.json (lg-impact)."""
    p = os.path.join(dirname, "deterministic", makeup + "-rs", "summary.json")
    if not os.path.exists(p):
        return None
    s = json.load(open(p))
    fb = s.get("first_break", {})
    frag = {f["body"]: f["count"] for f in s.get("fragments", [])} if isinstance(s.get("fragments"), list) else {}
    c = s.get("contact", {})
    ms = lambda v: v * 1e3 if isinstance(v, (int, float)) else None  # noqa: E731
    return {"first_break_top_ms": ms(fb.get("top")), "first_break_bottom_ms": ms(fb.get("bottom")),
            "first_episode_ms": ms(c.get("first_episode")), "peak_force_kN_per_m": (c.get("peak_force") or 0) * 1e-3 or None,
            "fragments_top": frag.get("top"), "fragments_bottom": frag.get("bottom")}


def zone_sentence(members, where):
    """What the members break outside the fine zone (`where` says where that is): members is a
    list of (member, breaks) with breaks a list of (time_ms, |x| mm, outside its ply's fine zone
    [, that zone's half-width mm]) per joint break, the member's first break of each ply among
    them under the key "first". Where no member breaks outside, how close to its zone's edge the
    farthest break of a ply whose zone ends comes (the half-widths given)."""
    out = [(k, [b[:2] for b in br["all"] if b[2]], br["first"]) for k, br in members]
    hit = [(k, o, first) for k, o, first in out if o]
    if not hit:
        inside = [(b[3] - b[1], b[1]) for _, br in members for b in br["all"] if len(b) > 3 and b[3] < lg_beam_scenes.L / 2 * 1e3]
        line = f"- breaks outside the fine zone ({where}, `tools/crack_zones.py`): none in {len(out)} members"
        if not inside:
            return line + "."
        margin, x = min(inside)
        return line + f"; the break nearest a zone's edge lies at {x:.0f} mm, {margin:.0f} mm inside it."
    far = max(x for _, o, _ in hit for _, x in o)
    early = min(t for _, o, _ in hit for t, _ in o)
    firsts_out = sum(1 for _, _, first in out if any(b[2] for b in first))
    firsts_far = max((b[1] for _, _, first in out for b in first), default=0.0)
    return (f"- breaks outside the fine zone ({where}, the coarse mesh, `tools/crack_zones.py`): in "
            f"{len(hit)} of {len(out)} members, {sum(len(o) for _, o, _ in hit)} joints in all, the farthest at "
            f"{far:.0f} mm, the earliest at {early:.3f} ms; the plies' first breaks lie "
            + (f"within {firsts_far:.0f} mm of the impact in every member, so the cracking order is not touched, but "
               "those cracks count in the fragments and the broken length unresolved." if not firsts_out else
               f"outside it in {firsts_out} member{'' if firsts_out == 1 else 's'}, so their cracking order is taken on the "
               "coarse mesh."))


def member_digest(h5):
    """What the page reads from a member's result, as plain data: its own scene (TOML text),
    every joint break's time and x with the plies' masks (crack_zones.ply_breaks), the top
    ply's breaks (crack_zones.top_ply_breaks, arrays as lists), where time.stop ended it and its
    last frame's time (s; None where time.stop did not end it), the impactor's first gap
    (first_gap), and per ply its first broken joint's drawn tensile strength (Pa) and whether
    it drew one (core_initiation.first_break)."""
    import h5py
    zones, t, x, plies = crack_zones.ply_breaks(h5)
    top = {k: v.tolist() if hasattr(v, "tolist") else v for k, v in crack_zones.top_ply_breaks(h5).items()}
    with h5py.File(h5, "r") as f:
        scene = f["meta/scene"][()].decode()
        released = float(f["/meta"].attrs["released_at"]) if "released_at" in f["/meta"].attrs else None
        last = max((float(g.attrs["time"]) for g in f["frames"].values()), default=None)
        firsts = {}
        if "/mesh/joint_flaw_share" in f and "/events/joint_breaks/time" in f:
            names = f["/mesh"].attrs["body_names"]
            names = (names.decode() if isinstance(names, bytes) else names).split(",")
            e = {k: f["/events/joint_breaks/" + k][()].tolist() for k in ("body", "time", "x", "y", "joint")}
            share, ft = f["/mesh/joint_flaw_share"][()].tolist(), f["/mesh/joint_tensile_strength"][()].tolist()
            for ply in ("top", "bottom"):
                first = core_initiation.first_break(e, names.index(ply), ft, share) if ply in names else None
                if first is not None:
                    firsts[ply] = [first[3], first[4]]
    return dict(scene=scene, zone=list(zones["top"]), zones={k: list(z) for k, z in zones.items()}, time=t.tolist(), x=x.tolist(), plies={k: m.tolist() for k, m in plies.items()},
                top_ply_breaks=top, released_at=released, last_frame=last, gap=member_gap(h5), first_breaks=firsts)


def member_digests(d, rows):
    """{member: member_digest} of an ensemble's finished members. Each digest is kept beside the
    result as member-KKKK.page.json and read from there once the result is gone (moved, deleted,
    or an ensemble kept as its tables only: the members' .summary and .beam rows, README), so the
    page comes out the same without the results."""
    out = {}
    for r in rows:
        if r["status"] == "done":
            g = kept_digest(os.path.join(d, f"member-{int(r['member']):04d}.h5"))
            if g is not None:
                out[int(r["member"])] = g
    return out


def kept_digest(h5):
    """member_digest of the result h5, written beside it (NAME.page.json); read from there where
    the result is gone; None where neither is there."""
    kept = h5[:-len(".h5")] + ".page.json"
    if os.path.exists(h5):
        g = member_digest(h5)
        with open(kept + ".tmp", "w") as f:
            json.dump(g, f)
        os.replace(kept + ".tmp", kept)
        return g
    if os.path.exists(kept):
        with open(kept) as f:
            return json.load(f)
    return None


def band_of(g):
    """crack_zones.band of a digest's top-ply breaks."""
    import numpy as np
    m = {k: np.asarray(v) if isinstance(v, list) else v for k, v in g["top_ply_breaks"].items()}
    m["mid"], m["horizontal"] = m["mid"].reshape(-1, 2), m["horizontal"].astype(bool)  # none broken: shape (0,)
    return crack_zones.band(m)


def zone_line(digests):
    """zone_sentence for an ensemble's finished members (member_digests; one kept before the
    plies had zones of their own has the top ply's for every ply)."""
    members, where = [], None
    for k, g in digests.items():
        zones = g.get("zones") or {ply: g["zone"] for ply in g["plies"]}
        plies = {ply: np.asarray(sel, dtype=bool) for ply, sel in g["plies"].items()}
        x = np.asarray(g["x"], dtype=float)
        far = crack_zones.outside(x, plies, zones)
        half = crack_zones.break_halves(len(x), plies, zones)
        br = [(float(tt) * 1e3, abs(float(xx)) * 1e3, bool(o), h * 1e3) for tt, xx, o, h in zip(g["time"], g["x"], far, half)]
        first = [min(b for b, m in zip(br, sel) if m) for sel in g["plies"].values() if any(sel)]
        members.append((k, {"all": br, "first": first}))
        where = zone_where({ply: z[0] for ply, z in zones.items()})
    return zone_sentence(members, where) if members else None


def zone_where(halves):
    """Where a member's coarse mesh lies, from its plies' fine half-widths (m): "|x| >= 150 mm"
    where they agree, else per ply (a ply fine over the whole beam has none)."""
    if len(set(halves.values())) == 1:
        return f"|x| >= {next(iter(halves.values())) * 1e3:g} mm"
    return "; ".join(f"the {ply} ply's |x| >= {h * 1e3:g} mm" if h < lg_beam_scenes.L / 2 else f"none in the {ply} ply"
                     for ply, h in halves.items())


def band_line(src, mk, digests):
    """How many members break the top ply along a horizontal band (tools/crack_zones.py), where
    the bands end and at what height (the lower or the upper half of the ply), and the same for
    the deterministic run."""
    ends, lengths, heights, n = [], [], [], 0
    for g in digests.values():
        n += 1
        b = band_of(g)
        if b["length"] >= crack_zones.BAND_MIN:
            ends.append(b["far"] * 1e3)
            lengths.append(b["length"] * 1e3)
            heights.append(b["height"] * 1e3)
    if not n:
        return None
    det = kept_digest(os.path.join(src, "deterministic", mk + "-rs.h5"))
    dtext = ""
    if det is not None:
        b = band_of(det)
        dtext = (f"; the deterministic run: {b['length'] * 1e3:.0f} mm to |x| = {b['far'] * 1e3:.0f} mm"
                 if b["length"] >= crack_zones.BAND_MIN else "; the deterministic run: none")
    low = [h for h in heights if h < PLY_HALF_MM]
    high = [h for h in heights if h >= PLY_HALF_MM]
    where = "; ".join(f"{len(hs)} in the ply's {half} half (median height {min(hs):.2f}-{max(hs):.2f} mm above its lower face)"
                      for hs, half in ((low, "lower"), (high, "upper, impacted")) if hs)
    return (f"- the top ply breaks along a horizontal band (at least {crack_zones.BAND_MIN * 1e3:g} mm of broken "
            f"horizontal joints beyond |x| = {crack_zones.CONE * 1e3:g} mm) in {len(ends)} of {n} members"
            + (f", {min(lengths):.0f}-{max(lengths):.0f} mm long, ending at |x| = {min(ends):.0f}-{max(ends):.0f} mm: {where}"
               if ends else "") + dtext + ". Whether, when and how far it runs changes with the mesh (`zone-edge.md`); on "
            "Gmsh's mesh it runs in the first row of edges above the lower face (`band-mode.md`). With a flawless "
            "interior (`strength.interior`, README) FTG-FTG's members 1-5 break no top-ply joint beyond |x| = 10 mm "
            "(`flawless-interior.md`): there the band starts at interior joints no crack has reached.")


def release_sentence(digests, end_ms):
    """Where the members ended, for an ensemble run with time.stop (their results' /meta
    released_at): empty when no member has it."""
    at, reached, before = [], 0, []
    for g in digests.values():
        if g["released_at"] is not None:
            at.append(g["released_at"] * 1e3)
            before.append(at[-1] - (g["last_frame"] * 1e3 if g["last_frame"] is not None else at[-1]))
        else:
            reached += 1
    if not at:
        return ""
    where = ("where each run ended" if max(before) <= 1e-9 else
             f"at each result's last frame, which lies {min(before):.3g}-{max(before):.3g} ms before the run's end in "
             f"{sum(1 for b in before if b > 1e-9)} of them (the binary that ran them wrote no frame where time.stop "
             "ended a run; it does since 2026-12-24)")
    return (f"Each member ran until the impactor had had no force for `time.stop.zero_for` (the sets in "
            f"`ensemble.txt`), at most to {end_ms:.3g} ms: {len(at)} members ended so, at {min(at):.3g}-{max(at):.3g} ms "
            f"(median {statistics.median(at):.3g} ms), and {reached} reached the end. Their fragments are counted "
            f"{where}, and no contact after that is simulated.")


def first_dt(log):
    """The time step a run's log gives (its first "dt = ..." line), s."""
    import re
    if not os.path.exists(log):
        return None
    for line in open(log):
        m = re.search(r"dt = ([0-9.e+-]+) s", line)
        if m:
            return float(m.group(1))
    return None


def step_sentence(src, d, mk):
    """The members differ from the deterministic run in more than their strengths: a joint's
    penalty is raised for its own strength (the exact fracture energy), and so the step."""
    dm = first_dt(os.path.join(d, "member-0001.log"))
    dd = first_dt(os.path.join(src, "deterministic", mk + "-rs.log"))
    if not dm or not dd:
        return ""
    return (f"- the members step at {dm:.4g} s (member 1) against the deterministic run's {dd:.4g} s: a joint's "
            "penalty is raised for its own strength (the exact fracture energy, README), so the drawn strengths "
            "also stiffen the joints and shorten the step; the members differ from the deterministic run in that "
            "as well as in their strengths.")


def deterministic_commands(dirname, record):
    """The lg-impact commands of the deterministic runs, from their logs in DIR/deterministic, and
    those an earlier generation recorded in `record` (kept with its sections), in first-seen order;
    the record is rewritten with them all."""
    cmds = open(record).read().splitlines() if os.path.exists(record) else []
    d = os.path.join(dirname, "deterministic")
    for name in sorted(os.listdir(d)) if os.path.isdir(d) else []:
        if name.endswith("-rs.log"):
            for line in open(os.path.join(d, name)):
                if "command: " in line:
                    cmd = line.split("command: ", 1)[1].strip().replace(ROOT, "")
                    if cmd not in cmds:
                        cmds.append(cmd)
                    break
    with open(record, "w") as f:
        f.write("".join(c + "\n" for c in cmds))
    return "; ".join(f"`{c}`" for c in cmds) if cmds else "command not found in DIR/deterministic"


FLAWLESS_FIRST = (" (every glass has a flawless interior: such a joint takes damage only once a neighbour has begun to "
                  "soften, so the damage it broke by started at a drawing joint)")


def flawless_glass(scene_text):
    """Whether every material with a strength table has a flawless interior (strength.interior)."""
    tables = [m["fracture"]["strength"] for m in tomllib.loads(scene_text).get("materials", {}).values()
              if "strength" in m.get("fracture", {})]
    return bool(tables) and all(t.get("interior") == "flawless" for t in tables)


def first_break_joints(digests):
    """Per ply, in how many members the first broken joint draws its strength (flaw share > 0),
    and the range of those joints' drawn strengths (MPa), from the members' digests."""
    out = {}
    for g in digests.values():
        for ply in ("top", "bottom"):
            if ply not in g["first_breaks"]:
                continue
            strength, drawn = g["first_breaks"][ply]
            o = out.setdefault(ply, {"n": 0, "drawn": 0, "strengths": []})
            o["n"] += 1
            if drawn:
                o["drawn"] += 1
                o["strengths"].append(strength * 1e-6)
    return out


def wilson(k, n, z=1.959964):
    """95 % Wilson score interval of k successes in n (convergence_report.wilson, at this page's z)."""
    return convergence_report.wilson(k, n, z)


def member_notes(d, rows):
    """Failed members with their reason (their .status), and the members in which joints broke
    whose capped penalty was too low for the exact fracture energy (their log's warning)."""
    failed, inexact = [], []
    for r in rows:
        k = int(r["member"])
        st = os.path.join(d, f"member-{k:04d}.status")
        if r["status"].startswith("failed") and os.path.exists(st):
            failed.append((k, open(st).read().strip()))
        log = os.path.join(d, f"member-{k:04d}.log")
        if r["status"] == "done" and os.path.exists(log):
            for line in open(log):
                if "broken joints had a capped penalty" in line:
                    n = int(line.split("[warning] ")[1].split()[0])
                    excess = float(line.split("up to ")[1].split()[0])
                    inexact.append((k, n, excess))
    return failed, inexact


def fmt(v, nd=3):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{nd}g}"


# A first contact episode ends where the force stays below 1 % of its peak for 0.2 ms (lg-impact's
# gap), so a run shows it whole only if it goes on 0.2 ms past the episode's end; the scenes'
# impactor first touches the glass at 0.01 ms (0.05 mm at 5 m/s), taken here as 0.011 ms.
EPISODE_GAP_MS, FIRST_CONTACT_MS = 0.2, 0.011


def contact_sentence(mk, rows, end_ms):
    """Where each contact duration the seed measured falls among the members' first contact
    episodes: the share of members whose episode is shorter. Only the members whose run shows
    the episode whole (its end plus the gap before the runs' end, end_ms) count; none, no sentence."""
    seed = SEED_CONTACT_MS.get(mk)
    whole = [r for r in rows if r["status"] == "done" and r["first_episode_ms"] != "" and end_ms and
             float(r["first_episode_ms"]) + FIRST_CONTACT_MS + EPISODE_GAP_MS <= end_ms]
    ep = sorted(values(whole, "first_episode_ms"))
    if not seed or not ep:
        return ""
    parts = [f"{c:.3g} ms is longer than {sum(1 for x in ep if x < c)} of the {len(ep)} members' first contact "
             f"episodes" for c in seed]
    return (f" The seed's measured contact: " + "; ".join(parts) +
            f" (theirs {ep[0]:.3g}-{ep[-1]:.3g} ms, median {statistics.median(ep):.3g} ms).")


# The impactor's first gap: the first stretch after its first contact in which its force stays
# below 1 % of the run's peak (the episode test above) for at least GAP_MIN_MS; shorter dips are
# the rattle of the first contact (0.002-0.023 ms in the v6 FTG-FTG members).
GAP_MIN_MS = 0.05


def contact_gaps(t_ms, force, min_ms=GAP_MIN_MS, frac=0.01):
    """Every gap of a force history after its first contact, as (start, length, open) in ms; open:
    it lasts to the run's end, so its length is a lower bound (kept whatever its length)."""
    peak = max(force, default=0.0)
    if peak <= 0:
        return []
    low = [f < frac * peak for f in force]
    out, k = [], low.index(False)  # from the first contact
    while k < len(low):
        if not low[k]:
            k += 1
            continue
        j = k
        while j < len(low) and low[j]:
            j += 1
        length = (t_ms[j] if j < len(low) else t_ms[-1]) - t_ms[k]
        if length >= min_ms or j == len(low):
            out.append((t_ms[k], length, j == len(low)))
        k = j
    return out


def first_gap(t_ms, force, min_ms=GAP_MIN_MS, frac=0.01):
    """The first of contact_gaps, or None."""
    g = contact_gaps(t_ms, force, min_ms, frac)
    return g[0] if g else None


def impactor_force(path):
    """(times in ms, force magnitudes) of a result's probe impactor_total."""
    import h5py
    with h5py.File(path, "r") as f:
        t = [x * 1e3 for x in f["series/time"][:]]
        p = f["series/probes/impactor_total"]
        return t, [math.hypot(a, b) for a, b in zip(p["force_x"][:], p["force_y"][:])]


def member_gap(path):
    """first_gap of a member's impactor force (series/probes/impactor_total), or None."""
    return first_gap(*impactor_force(path))


def gap_sentence(gaps):
    """What the members' first gaps ({member: (start, length, open)}) say about their first
    contact episodes: those whose first gap is shorter than the gap that ends an episode
    (EPISODE_GAP_MS) go on past it, the others end there."""
    if not gaps:
        return ""
    g = list(gaps.values())
    starts = [x[0] for x in g]
    back = [x for x in g if x[1] < EPISODE_GAP_MS and not x[2]]
    gone = [x for x in g if x[1] >= EPISODE_GAP_MS]
    open_short = [x for x in g if x[1] < EPISODE_GAP_MS and x[2]]
    s = (f"- the impactor first leaves the glass (its force below 1 % of the peak for at least {GAP_MIN_MS:g} ms) at "
         f"{min(starts):.3g}-{max(starts):.3g} ms (median {statistics.median(starts):.3g} ms) in {len(g)} of "
         f"{len(g)} members.")
    if back:
        s += (f" In {len(back)} the contact comes back after {min(x[1] for x in back):.3g}-"
              f"{max(x[1] for x in back):.3g} ms, less than the {EPISODE_GAP_MS:g} ms that ends an episode, so "
              "their first episode goes on.")
    if gone:
        cut = sum(1 for x in gone if x[2])
        s += (f" In {len(gone)} the gap lasts at least {EPISODE_GAP_MS:g} ms and the first episode ends at it"
              + (f"; {cut} of these runs ended within that gap, so how long it lasts is not known" if cut else "")
              + ".")
    if open_short:
        s += (f" In {len(open_short)} the run ended within its first gap, {min(x[1] for x in open_short):.3g}-"
              f"{max(x[1] for x in open_short):.3g} ms after it began: whether the contact comes back is not shown.")
    if back:
        s += (f" A first episode thus ends at the first of the impactor's gaps that reaches {EPISODE_GAP_MS:g} ms, "
              "after the shorter gaps before it; what sets the gaps' lengths is not known.")
    return s


def experiment_sentence(mk, b):
    """Whether the model's interval for P(bottom first) and the specimens' overlap."""
    if mk not in SEED_COUNTS or not b["done"]:
        return ""
    k, n = SEED_COUNTS[mk]
    lo, hi = wilson(k, n)
    mlo, mhi = b["p_bottom_first_ci95"]
    verdict = "overlap" if mlo <= hi and lo <= mhi else "do not overlap"
    return (f" The specimens' {k} of {n} gives the 95 % Wilson interval {fmt(lo)}-{fmt(hi)}; the model's "
            f"{fmt(mlo)}-{fmt(mhi)} and it {verdict}.")


def summary_of_rows(rows):
    """The page's row from a members' table: members, done, failed, top and bottom first, and
    P(bottom first) over the done members with its Wilson interval (as lg-impact's beam.json)."""
    done = [r for r in rows if r["status"] == "done"]
    bottom = sum(r["first_ply"] == "bottom" for r in done)
    top = sum(r["first_ply"] == "top" for r in done)
    lo, hi = wilson(bottom, len(done)) if done else (None, None)
    b = dict(members=len(rows), done=len(done), top_first=top, bottom_first=bottom,
             p_bottom_first=bottom / len(done) if done else None, p_bottom_first_ci95=[lo, hi])
    return b, sum(r["status"].startswith("failed") for r in rows)


def section(src, mk, out, name):
    """A make-up's section of the page from its runs in src, and its row (beam.json, failed)."""
    d = os.path.join(src, mk + "-ensemble")
    b = json.load(open(os.path.join(d, "beam.json")))
    rows = read_rows(os.path.join(d, "beam.csv"))
    det = deterministic(src, mk)
    png = os.path.join(out, name, mk + ".png")
    for f in ("beam.csv", "pool.json"):  # the members' table and the pool's use, beside the page
        if os.path.exists(os.path.join(d, f)):
            shutil.copy(os.path.join(d, f), os.path.join(out, name, f"{mk}-{f}"))
    histograms(mk, rows, det, png)
    ens = open(os.path.join(d, "ensemble.txt")).read().replace(ROOT, "").strip().splitlines()
    end_ms = next((float(x.split()[1]) * 1e3 for x in ens if x.startswith("end_time ") and float(x.split()[1]) > 0), None)
    digests = member_digests(d, rows)
    if end_ms is None and digests:  # no --end-time: the scene's own end (a member's scene)
        end_ms = float(tomllib.loads(next(iter(digests.values()))["scene"]).get("time", {}).get("end", 0)) * 1e3 or None
    cut = sum(1 for x in values(rows, "contact_ms") if end_ms and x >= 0.95 * end_ms)
    drift = lg_report.scene_drift_of_text(digests[1]["scene"], "Its members' scene") if 1 in digests else []
    lines = [f"## {mk}", ""] + drift + ["Ensemble definition (`ensemble.txt`):", "", "    " + "\n    ".join(ens), "",
             f"Members done: {b['done']} of {b['members']}. Bottom ply first in {b['bottom_first']}, top ply first "
             f"in {b['top_first']}: P(bottom first) = {fmt(b['p_bottom_first'])} "
             f"(95 % Wilson interval {fmt(b['p_bottom_first_ci95'][0])}-{fmt(b['p_bottom_first_ci95'][1])}).",
             f"Seed's experiments: {SEED.get(mk, 'none')}." + experiment_sentence(mk, b)
             + contact_sentence(mk, rows, end_ms),
             (f"The runs end at {end_ms:.3g} ms; in {cut} members the contact lasts to within 5 % of the end, so "
              "their contact figures are cut by it." if end_ms else "")]
    lines += [x for x in [release_sentence(digests, end_ms or 0.0)] if x] + [""]
    gaps = {k: tuple(g["gap"]) if g["gap"] else None for k, g in digests.items()}
    lines += [
             "| quantity | n | mean | sd | 95 % interval of the mean | quartiles | deterministic | members below / equal / above it |",
             "|---|---|---|---|---|---|---|---|"]
    lines += quantity_rows(b["quantities"], rows, det)
    for ply, o in first_break_joints(digests).items():
        st = o["strengths"]
        lines.append(f"- {ply} ply: the first broken joint draws its strength in {o['drawn']} of {o['n']} members"
                     + (f" (its drawn tensile strength {min(st):.3g}-{max(st):.3g} MPa, to which a tempering stress adds where the ply has one)"
                        if st else "") + f"; in the other {o['n'] - o['drawn']} it is a joint that keeps tensile_strength"
                     + (FLAWLESS_FIRST if o["n"] > o["drawn"] and digests and flawless_glass(next(iter(digests.values()))["scene"])
                        else "") + ".")
    bl = band_line(src, mk, digests)
    if bl:
        lines.append(bl)
    zl = zone_line(digests)
    if zl:
        lines.append(zl)
    failed, inexact = member_notes(d, rows)
    for k, why in failed:
        lines.append(f"- member {k} failed: `{why[:400]}`")
    if inexact:
        lo, hi = min(n for _, n, _ in inexact), max(n for _, n, _ in inexact)
        count = f"{lo} broken joint{'s' if lo > 1 else ''} each" if lo == hi else f"{lo}-{hi} broken joints"
        lines.append(f"- in {len(inexact)} of {b['done']} members, {count} had a penalty held at the step's cap, too low "
                     f"for the exact fracture energy (each dissipated up to {max(e for _, _, e in inexact):.3g} J/m^2 "
                     "more than G; the members' logs).")
    gs = gap_sentence({k: v for k, v in gaps.items() if v})
    if gs:
        lines.append(gs)
    steps = step_sentence(src, d, mk)
    if steps:
        lines.append(steps)
    lines += ["", f"![{mk} histograms]({name}/{mk}.png)", ""]
    return lines, (b, len(failed))


def quantity_rows(q, rows, det):
    """The section's table: each quantity's distribution beside the deterministic run."""
    lines = []
    for key, label in QUANTITIES:
        s = q.get(key, {"n": 0})
        dv = det.get(key) if det else None
        if s["n"] == 0:
            lines.append(f"| {label} | 0 | - | - | - | - | {fmt(dv)} | - |")
            continue
        cmp = "-"
        if dv is not None:
            v = values(rows, key)
            # "equal": within 1 % of the deterministic value (or 0.5 for counts).
            tol = 0.5 if key.startswith("fragments") else 0.01 * abs(dv)
            cmp = f"{sum(x < dv - tol for x in v)} / {sum(abs(x - dv) <= tol for x in v)} / {sum(x > dv + tol for x in v)}"
        lines.append(f"| {label} | {s['n']} | {fmt(s['mean'])} | {fmt(s['sd'])} | {fmt(s['ci95'][0])}-{fmt(s['ci95'][1])} | "
                     f"{fmt(s['quartiles'][0])}, {fmt(s['quartiles'][1])}, {fmt(s['quartiles'][2])} | {fmt(dv)} | {cmp} |")
    return lines


def kept_section(out, name, mk):
    """A make-up whose runs are not in src keeps the section an earlier generation wrote
    (OUT/NAME/<MK>.md) and takes its row from the members' table kept beside it; None if neither."""
    sec, csv_path = os.path.join(out, name, mk + ".md"), os.path.join(out, name, f"{mk}-beam.csv")
    if not (os.path.exists(sec) and os.path.exists(csv_path)):
        return None
    return open(sec).read().rstrip("\n").split("\n") + [""], summary_of_rows(read_rows(csv_path))


def split_page(page):
    """The sections (## MAKEUP to the next) of a page written before sections had files of their
    own, by make-up, so that a page of this tool is never lost when its runs are."""
    if not os.path.exists(page):
        return {}
    text = open(page).read()
    parts = re.split(r"(?m)^(?=## )", text)[1:]
    out = {}
    for p in parts:
        mk = p.split("\n", 1)[0][3:].strip()
        if mk in SEED:
            out[mk] = p.rstrip("\n") + "\n"
    return out


def seed_model_paragraph(summary_rows):
    """What the seed's own simulation gives for the cracking order, beside where the members' interval
    and the specimens' interval overlap (the rows of the page's first table)."""
    apart, overlap = [], []
    for mk, b, _ in summary_rows:
        k, n = SEED_COUNTS.get(mk, (None, None))
        if not n or not b["done"]:  # no specimens stated, or no member finished yet
            continue
        lo, hi = wilson(k, n)
        lo_m, hi_m = b["p_bottom_first_ci95"]
        (overlap if lo_m <= hi and lo <= hi_m else apart).append(mk)
    said = ("The seed's own FEM/DEM simulation cannot give the bottom-first order either: in its words the "
            "glass breakage \"always initiate[s] with the crushing cracks in the top layer\", and its authors give "
            "that as why their simulated contact lasts longer than measured (section 3.2.3, \"Impact force\", with Fig. 12). ")
    parts = []
    if apart:
        parts.append("the members' interval and the specimens' do not overlap for " + ", ".join(apart))
    if overlap:
        parts.append("they overlap for " + ", ".join(overlap))
    return said + ("Here " + "; ".join(parts) + "." if parts else "")


USAGE = ("usage: lg_ensembles.py [RESULTS_DIR] [--name NAME] [--out DIR]\n"
         "  RESULTS_DIR: lg-impact --members's --out-dir (default results/lg-ensembles), its\n"
         "  MK-ensemble/beam.json read; writes DIR/NAME.md (default docs/results/ensembles.md)")


def main():
    args = [a for a in sys.argv[1:]]
    if "-h" in args or "--help" in args:
        print(USAGE)
        return
    out = "docs/results"
    if "--out" in args:
        i = args.index("--out")
        out = args[i + 1]
        del args[i:i + 2]
    name = "ensembles"
    if "--name" in args:
        i = args.index("--name")
        name = args[i + 1]
        del args[i:i + 2]
    unknown = [a for a in args if a.startswith("-")]
    if unknown or len(args) > 1:
        sys.exit(f"lg_ensembles.py: unexpected argument {(unknown or args[1:])[0]!r}\n{USAGE}")
    src = args[0] if args else "results/lg-ensembles"
    if not os.path.isdir(src):  # a clone without results/: the page keeps the sections it has
        print(f"lg_ensembles.py: {src}: no such directory; the page keeps its sections", file=sys.stderr)
    os.makedirs(os.path.join(out, name), exist_ok=True)
    for mk, text in split_page(os.path.join(out, name + ".md")).items():
        if not os.path.exists(os.path.join(out, name, mk + ".md")):
            with open(os.path.join(out, name, mk + ".md"), "w") as f:
                f.write(text)
    commands = deterministic_commands(src, os.path.join(out, name, "deterministic-commands.txt"))
    lines = ["# The beam as a probability (lg-impact --members)", "",
             f"Generated by `tools/lg_ensembles.py {src}" + (f" --name {name}" if name != "ensembles" else "") + "` from the ensembles' `beam.csv` and `beam.json`; "
             "the deterministic column is the same scene without drawn strengths (`<MAKEUP>-rs`, same fine zone and "
             "end time, `DIR/deterministic/`, with the same Coulomb term as the members (the scenes have it since "
             "2026-12-22; before, it was given by `--set`): " + commands + "). Times are from t = 0 (the impactor's tip 0.05 mm above "
             "the glass, contact at about 0.01 ms). A failed member is one the model refused or that stopped with "
             "an error; it counts in neither ply's share. The peak force is the largest of a member's samples (one "
             "every 0.25 us), not of its steps, which can be up to 5 % higher (README, \"The ensembles v10\").", ""]
    found = {d[:-len("-ensemble")] for d in os.listdir(src) if d.endswith("-ensemble")} if os.path.isdir(src) else set()
    summary_rows, kept = [], []
    head = len(lines)
    for mk in sorted(set(SEED)):
        if mk in found and os.path.exists(os.path.join(src, mk + "-ensemble", "beam.json")):
            sec, row = section(src, mk, out, name)
            with open(os.path.join(out, name, mk + ".md"), "w") as f:
                f.write("\n".join(sec).rstrip("\n") + "\n")
        else:
            k = kept_section(out, name, mk)
            if k is None:
                continue
            sec, row = k
            kept.append(mk)
        lines += sec
        summary_rows.append((mk,) + row)
    table = ["| make-up | members done | failed | bottom ply first | P(bottom first), 95 % Wilson | seed's specimens, bottom first |",
             "|---|---|---|---|---|---|"]
    for mk, b, nf in summary_rows:
        k, n = SEED_COUNTS.get(mk, (None, None))
        seed = f"{k} of {n} ({fmt(wilson(k, n)[0])}-{fmt(wilson(k, n)[1])})" if n else "not stated"
        table.append(f"| {mk} | {b['done']} of {b['members']} | {nf} | {b['bottom_first']} | {fmt(b['p_bottom_first'])} "
                     f"({fmt(b['p_bottom_first_ci95'][0])}-{fmt(b['p_bottom_first_ci95'][1])}) | {seed} |")
    table += ["", seed_model_paragraph(summary_rows)]
    if kept:
        table += ["", f"Kept from an earlier generation (their runs are not in {src} here; each section is "
                  f"`{name}/<MAKEUP>.md`, its row from `{name}/<MAKEUP>-beam.csv`): " + ", ".join(kept) + "."]
    done = {mk for mk, _, _ in summary_rows}
    missing = [mk for mk in ["ANG-FTG", "FTG-ANG", "HSG-FTG", "FTG-HSG", "HSG-HSG", "FTG-FTG"] if mk not in done]
    if missing:
        table += ["", f"Not yet run to the end (no `beam.json` in {src}): " + ", ".join(missing) + "."]
    lines[head:head] = table + [""]
    with open(os.path.join(out, name + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {os.path.join(out, name + '.md')} ({len(summary_rows)} make-ups, {len(kept)} kept)")


if __name__ == "__main__":
    main()
