#!/usr/bin/python3
"""Where the beam's cracks lie against its mesh zones (issue 27, item 1: the fine zone should
cover every crack, none ending on a zone boundary).

    /usr/bin/python3 tools/crack_zones.py [DIR] [--ensembles EDIR] [--out docs/results/crack-zones.md]

DIR holds lg-impact results <MAKEUP>.h5 and <MAKEUP>-rs.h5 (default results/lg-beam-1mm). For
each run and glass ply: the broken glass joints by zone (the fine zone and the transition beyond
it as the run's own scene, /meta/scene, gives them; the coarse rest), the largest
|x|, when the first break outside the fine zone came, and the same counts before 0.3 ms (the
window of the ensembles and of the study's early stage). With --ensembles, the same for every
member of the ensembles there (EDIR/<MAKEUP>-ensemble/member-KKKK.h5, lg-impact --members).
"""
import glob
import os
import sys
import tomllib

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lg_beam_scenes import fine_zone  # noqa: E402

MAKEUPS = ["ANG-FTG", "FTG-ANG", "HSG-FTG", "FTG-HSG", "HSG-HSG", "FTG-FTG"]
EARLY = 3e-4
FAR = 0.1  # m: breaks this far from the impact line, where the ensembles' farthest cracks run
HORIZONTAL = np.deg2rad(20.0)   # a joint within 20 degrees of the x axis is horizontal
CONE = 0.02                     # m: |x| beyond this is away from the impact's cone
BAND_MIN = 0.01                 # m of broken horizontal joints beyond CONE in the top ply: a band


def top_ply_breaks(path):
    """The top ply's broken joints of one result: their ends, midpoints, lengths, times, whether
    horizontal; the ply's lower face (its shape's lower y, from the result's own scene), the fine
    zone, the mesh's triangles and the result's end time."""
    with h5py.File(path, "r") as f:
        scene = tomllib.loads(f["meta/scene"][()].decode())
        names = [b["name"] for b in scene["bodies"]]
        top = names.index("top")
        face = float(scene["bodies"][top]["shape"]["min"][1])
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
        bj, bb = f["events/joint_breaks/joint"][:], f["events/joint_breaks/body"][:]
        bt = f["events/joint_breaks/time"][:]
        triangles = f["mesh/triangle_body"].shape[0]
        end = float(f["series/time"][-1])
    j = bj[bb == top]
    t = bt[bb == top]
    a, b = nodes[J[j, 0]], nodes[J[j, 1]]
    d = b - a
    mid = 0.5 * (a + b)
    ang = np.abs(np.arctan2(d[:, 1], d[:, 0]))
    horiz = np.minimum(ang, np.pi - ang) < HORIZONTAL
    zone, width = fine_zone(scene)
    return dict(ends=np.stack([a, b], axis=1), mid=mid, length=np.hypot(d[:, 0], d[:, 1]), horizontal=horiz, time=t,
                face=face, zone=zone, width=width, all_triangles=triangles, end=end)


def band(m, until=None):
    """The broken horizontal joints of the top ply away from the cone (by `until`, s, if given):
    length (m), farthest |x|, height above the ply's lower face (median, m), and the time of the
    farthest one."""
    sel = m["horizontal"] & (np.abs(m["mid"][:, 0]) > CONE)
    if until is not None:
        sel &= m["time"] <= until * (1 + 1e-9)
    if not sel.any():
        return dict(length=0.0, far=None, height=None, t_far=None)
    x = np.abs(m["mid"][sel, 0])
    k = int(np.argmax(x))
    return dict(length=float(m["length"][sel].sum()), far=float(x[k]),
                height=float(np.median(m["mid"][sel, 1]) - m["face"]), t_far=float(m["time"][sel][k]))


def zone_of(f, body="top"):
    """(half-width of the fine zone, width of its transition) of a result's body, from its own
    scene (the body's first refine box, as tools/lg_beam_scenes.py writes it)."""
    return fine_zone(tomllib.loads(f["meta/scene"][()].decode()), body)


def break_halves(n, plies, zones):
    """Each of n breaks' fine-zone half-width (m): its own ply's (plies: per ply the mask of its
    breaks; zones: per ply (half-width, transition)); a break of no ply (an interface joint) the
    top ply's."""
    half = np.full(n, float(zones["top"][0]))
    for ply, sel in plies.items():
        half = np.where(sel, float(zones[ply][0]), half)
    return half


def outside(x, plies, zones):
    """The breaks (|x| per break, m) outside their own ply's fine zone (break_halves)."""
    return np.abs(x) >= break_halves(len(x), plies, zones)


def zone_text(zones):
    """The zones column: "150 + 40" where every ply has the same zone, else per ply."""
    z = {ply: f"{h * 1e3:g} + {w * 1e3:g}" for ply, (h, w) in zones.items()}
    return next(iter(z.values())) if len(set(z.values())) == 1 else ", ".join(f"{p} {v}" for p, v in z.items())


def counts(x, zone):
    half, width = zone
    a = np.abs(x)
    fine = a < half
    trans = (a >= half) & (a < half + width)
    return int(fine.sum()), int(trans.sum()), int((~fine & ~trans).sum())


def ply_breaks(path):
    """Per glass ply ("top", "bottom", those the result has) its fine zone (zone_of), every joint
    break's time (s) and x (m), and per ply the mask of its breaks."""
    with h5py.File(path, "r") as f:
        names = f["/mesh"].attrs["body_names"]
        names = (names.decode() if isinstance(names, bytes) else names).split(",")
        t, x, b = (f["/events/joint_breaks/" + k][:] for k in ("time", "x", "body"))
        plies = [ply for ply in ("top", "bottom") if ply in names]
        zones = {ply: zone_of(f, ply) for ply in plies}
    return zones, t, x, {ply: b == names.index(ply) for ply in plies}


def run_rows(path, name):
    zones, t, x, plies = ply_breaks(path)
    rows, firsts = [], []
    for ply in ("top", "bottom"):
        sel, zone = plies[ply], zones[ply]
        tx, xx = t[sel], x[sel]
        f_, tr, co = counts(xx, zone)
        ef, etr, eco = counts(xx[tx < EARLY], zone)
        out = np.abs(xx) >= zone[0]
        first_out = f"{tx[out].min() * 1e3:.3f}" if out.any() else "-"
        if out.any():
            firsts.append(float(tx[out].min()))
        far = f"{np.abs(xx).max() * 1e3:.0f}" if len(xx) else "-"
        bd = band(top_ply_breaks(path)) if ply == "top" else None
        band_text = "-" if bd is None else (f"{bd['length'] * 1e3:.0f} mm to {bd['far'] * 1e3:.0f}" if bd["length"] >= BAND_MIN
                                            else "none")
        rows.append(f"| {name} | {zone[0] * 1e3:g} + {zone[1] * 1e3:g} | {ply} | {len(xx)} | {f_} / {tr} / {co} | {far} | "
                    f"{first_out} | {ef} / {etr} / {eco} | {band_text} |")
    return rows, firsts


def ensemble_rows(edir):
    """Per make-up ensemble: how many members break a glass joint outside the fine zone, how far
    and how early."""
    rows = []
    for mk in MAKEUPS:
        paths = sorted(glob.glob(os.path.join(edir, mk + "-ensemble", "member-[0-9][0-9][0-9][0-9].h5")))
        far, first, out, zones, ys, bands = [], [], 0, None, [], []
        for p in paths:
            try:
                zones, t, x, plies = ply_breaks(p)
                with h5py.File(p, "r") as f:
                    y = f["/events/joint_breaks/y"][:]
                    end = float(f["series/time"][-1])
                b = band(top_ply_breaks(p))
            except (OSError, KeyError):  # a member still running (its result open for writing)
                continue
            a = np.abs(x)
            if b["length"] >= BAND_MIN:
                bands.append(b["far"])
            ys += list(y[a > FAR])
            far.append(a.max() if len(a) else 0.0)
            o = outside(x, plies, zones)
            if o.any():
                out += 1
                first.append(t[o].min())
        if far:
            rows.append(f"| {mk} | {zone_text(zones)} | {len(far)} | {end * 1e3:.3g} | {out} | "
                        f"{max(far) * 1e3:.0f} | {np.median(far) * 1e3:.0f} | "
                        + (f"{min(first) * 1e3:.3f}" if first else "-") + " | "
                        + (f"{len(ys)}, y {min(ys) * 1e3:.1f}-{max(ys) * 1e3:.1f}" if ys else "0") + " | "
                        + f"{len(bands)} | " + (f"{np.median(bands) * 1e3:.0f} ({min(bands) * 1e3:.0f}-{max(bands) * 1e3:.0f})"
                                                if bands else "-") + " |")
    return rows


def main():
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", nargs="?", default="results/lg-beam-1mm")
    ap.add_argument("--ensembles", action="append", default=[], help="a folder of ensembles (repeatable)")
    ap.add_argument("--out", default="docs/results/crack-zones.md")
    a = ap.parse_args()
    src, out = a.dir, a.out
    cmd = src + "".join(f" --ensembles {e}" for e in a.ensembles)
    lines = ["# Where the beam's cracks lie against its mesh zones", "",
             f"Generated by `/usr/bin/python3 tools/crack_zones.py {cmd}` from the lg-impact results there (the "
             "reports' runs, `docs/results/summary.md`). Zones as each run's own scene gave them (column 2: the fine "
             "zone's half-width over the full depth + the transition beyond it where the size grows to the coarse "
             "glass size, mm), the coarse rest. A break is a glass joint's failure at its midpoint's x. Issue 27 asks "
             "that the fine zone cover every crack. A *band* is at least 10 mm of broken horizontal joints (within 20 "
             "degrees of the x axis) in the top ply beyond |x| = 20 mm: a crack along the ply's lower face, about one "
             "element above it (`docs/results/zone-edge.md`).", "",
             "| run | zone, mm | ply | breaks to the end | fine / transition / coarse | largest abs(x), mm | "
             f"first break outside the fine zone, ms | before {EARLY * 1e3:g} ms: fine / transition / coarse | "
             "the top ply's band: length, to |x| (mm) |",
             "|---|---|---|---|---|---|---|---|---|"]
    missing, outside, runs = [], [], 0
    for mk in MAKEUPS:
        for suffix in ("", "-rs"):
            p = os.path.join(src, mk + suffix + ".h5")
            if os.path.exists(p):
                rows, firsts = run_rows(p, mk + suffix)
                lines += rows
                runs += 1
                if firsts:
                    outside.append((min(firsts), mk + suffix))
            else:
                missing.append(mk + suffix)
    if outside:
        t, name = min(outside)
        lines += ["", f"In {len(outside)} of {runs} runs some glass joint breaks outside the fine zone; the earliest "
                  f"such break comes at {t * 1e3:.3f} ms ({name}). So the requirement is not met by the scenes these runs were made with "
                  "(their zone in column 2)."]
    if missing:
        lines += ["", "Not found in " + src + ": " + ", ".join(missing) + "."]
    for edir in a.ensembles:
        er = ensemble_rows(edir)
        lines += ["", f"## The ensembles in {edir}", "",
                  "| make-up | zone, mm | members | to (ms) | members with a break outside the fine zone | "
                  "farthest break, mm | median of the members' farthest, mm | earliest break outside, ms | "
                  f"breaks beyond |x| = {FAR * 1e3:g} mm, all members: count, y range (mm) | members with a band in the "
                  "top ply | where the bands end: median |x| (range), mm |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"] + er
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote " + out)


if __name__ == "__main__":
    main()
