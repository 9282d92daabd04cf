#!/usr/bin/python3
"""Which drawn strengths decide whether a ply's first break is under the impactor (issue 28).

An ensemble varies only the drawn strengths on one mesh, so every member has the same joints.
Where a ply's first broken joint is the same joint in many members (the crushing under the head)
and that joint draws no flaw (a flawless interior, README "Glass strength as a distribution"),
it can only take damage once one of its neighbours (the other crack joints of its two triangles,
fracture_update.cpp reach_neighbours) has; so the neighbours that draw, and the joint itself
where it draws, are the ones whose strengths can decide it. This prints, member by member, the ply's first break and the drawn
strengths of that joint and of its neighbours, split by whether the member's first break is
that joint ("at the joint") or elsewhere; for each drawing one (the joint itself where it
draws, and its drawing neighbours) the range of its strength in each group; and how many members
at the joint draw every one of them at least as strong as the weakest a member elsewhere has,
with the Weibull probability of that draw.

  tools/head_joints.py DIR [--ply top] [--figure PNG]   # DIR: an ensemble's folder of member-KKKK.h5
  (--figure: where two joints draw, each member's two strengths, marked by where its first break is)
"""
import argparse
import hashlib
import os
from collections import Counter
from pathlib import Path

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

import tomllib  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402


def neighbours(joints, triangles, j):
    """The other joints of joint j's two triangles: those with two nodes in one of them. A
    joint's four nodes are an edge of each of its two triangles (mesh/joints: i0, i1, j0, j1)."""
    ends = set(int(n) for n in joints[j])
    tris = [t for t in range(len(triangles)) if len(ends & set(int(n) for n in triangles[t])) >= 2]
    nodes = [set(int(n) for n in triangles[t]) for t in tris]
    return [k for k in range(len(joints))
            if k != j and any(len(set(int(n) for n in joints[k]) & tn) >= 2 for tn in nodes)]


def member(path, ply):
    """First break of the ply (joint, time, x, y) and the joints' drawn strengths and shares."""
    with h5py.File(path, "r") as f:
        names = f["/mesh"].attrs["body_names"]
        names = (names.decode() if isinstance(names, bytes) else names).split(",")
        b = names.index(ply)
        e = f["events/joint_breaks"]
        sel = e["body"][:] == b
        first = None
        if sel.any():
            i = int(np.argmin(np.where(sel, e["time"][:], np.inf)))
            first = (int(e["joint"][i]), float(e["time"][i]), float(e["x"][i]), float(e["y"][i]))
        return dict(first=first, strength=f["mesh/joint_tensile_strength"][:], share=f["mesh/joint_flaw_share"][:],
                    mesh=hashlib.sha256(f["mesh/nodes"][:].tobytes() + f["mesh/joints"][:].tobytes()).hexdigest())


def split(rows, joint, drawing):
    """Per drawing joint: (lowest, highest) strength among the members whose first break is the
    joint, and among the others."""
    out = {}
    for k in drawing:
        at = [r["strength"][k] for r in rows.values() if r["first"] and r["first"][0] == joint]
        other = [r["strength"][k] for r in rows.values() if not (r["first"] and r["first"][0] == joint)]
        out[k] = ((min(at), max(at)) if at else None, (min(other), max(other)) if other else None)
    return out


def one_mesh(rows):
    """0 where every member has the same mesh (nodes and joints), else how many meshes there are."""
    n = len(set(r["mesh"] for r in rows.values()))
    return 0 if n <= 1 else n


def rule(rows, joint, drawing):
    """The lowest strength each drawing joint has among the members whose first break is
    elsewhere, and how many members at the joint have every drawing joint at or above it (0: in
    every member at the joint one of them draws lower than in any member elsewhere)."""
    other = [r for r in rows.values() if not (r["first"] and r["first"][0] == joint)]
    if not other:
        return None, None
    low = {k: min(r["strength"][k] for r in other) for k in drawing}
    at = [r for r in rows.values() if r["first"] and r["first"][0] == joint]
    return low, sum(all(r["strength"][k] >= low[k] for k in drawing) for r in at)


def survival(share, s, law):
    """Weibull probability that a joint of flaw share `share` draws at least s (engine/setup/
    strength.cpp: f = scale (reference / share)^(1/m) (-ln u)^(1/m))."""
    return float(np.exp(-(share / law["reference"]) * (s / law["scale"]) ** law["modulus"]))


def ply_law(path, ply):
    """The ply's material's [fracture.strength] table from the member's scene."""
    with h5py.File(path, "r") as f:
        scene = tomllib.loads(f["meta/scene"][()].decode())
    mat = next(b["material"] for b in scene["bodies"] if b["name"] == ply)
    return scene["materials"][mat]["fracture"]["strength"]


def figure(rows, joint, drawing, low, path):
    """The two drawing joints' strengths of every member, at the joint or elsewhere, with the
    corner of both at least their lowest elsewhere."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    a, b = drawing
    fig, ax = plt.subplots(figsize=(5, 4))
    for at, mark, label in ((True, "x", f"first break at joint {joint}"), (False, "o", "first break elsewhere")):
        pts = [(r["strength"][a] / 1e6, r["strength"][b] / 1e6) for r in rows.values()
               if bool(r["first"] and r["first"][0] == joint) == at]
        if pts:
            ax.scatter(*zip(*pts), marker=mark, label=f"{label} ({len(pts)})")
    ax.axvline(low[a] / 1e6, color="grey", lw=0.8, ls="--")
    ax.axhline(low[b] / 1e6, color="grey", lw=0.8, ls="--")
    ax.set_xlabel(f"joint {a}: drawn strength (MPa)")
    ax.set_ylabel(f"joint {b}: drawn strength (MPa)")
    ax.legend(fontsize=8)
    ax.set_title(f"{len(rows)} members: the two drawing neighbours of joint {joint}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--ply", default="top")
    ap.add_argument("--figure")
    a = ap.parse_args()
    rows, done = {}, []
    for p in sorted(Path(a.dir).glob("member-*.h5")):
        status = p.with_suffix(".status")
        if status.exists() and status.read_text().startswith("done"):
            rows[int(p.stem.split("-")[1])] = member(p, a.ply)
            done.append(p)
    meshes = one_mesh(rows)
    if meshes:
        raise SystemExit(f"head_joints.py: the members' meshes differ ({meshes} meshes; an ensemble run with "
                         "--mesh-seeds), so a joint's number is not the same joint in two members")
    firsts = Counter(r["first"][0] for r in rows.values() if r["first"])
    if not firsts:
        print(f"no member breaks its {a.ply} ply")
        return
    joint, count = firsts.most_common(1)[0]
    with h5py.File(done[0], "r") as f:  # the members' one mesh
        joints, triangles = f["mesh/joints"][:], f["mesh/triangles"][:]
    nb = neighbours(joints, triangles, joint)
    one = next(iter(rows.values()))
    # The joints whose draws can decide it: the joint itself where it draws, and its drawing
    # neighbours.
    drawing = [k for k in [joint] + nb if one["share"][k] > 0]
    shares = ", ".join(f"{one['share'][k]:.4g}" for k in drawing)
    print(f"{len(rows)} members done; the {a.ply} ply's most common first broken joint: {joint} in {count} "
          f"(flaw share {one['share'][joint]:.4g}); its neighbours {nb}; drawing: {drawing} (shares {shares})")
    for m, r in sorted(rows.items(), key=lambda kv: (not (kv[1]["first"] and kv[1]["first"][0] == joint), kv[0])):
        j, t, x, y = r["first"] if r["first"] else (None, float("nan"), float("nan"), float("nan"))
        where = "at the joint" if j == joint else "elsewhere"
        draws = " ".join(f"{k}: {r['strength'][k] / 1e6:.1f} MPa" for k in dict.fromkeys([joint] + drawing))
        print(f"member {m:2d} {where:12s} first break {t * 1e3:.4f} ms at x {x * 1e3:.2f} mm, y {y * 1e3:.2f} mm | {draws}")
    for k, (at, other) in split(rows, joint, drawing).items():
        fmt = lambda r: f"{r[0] / 1e6:.1f}-{r[1] / 1e6:.1f} MPa" if r else "-"  # noqa: E731
        print(f"joint {k}: {fmt(at)} where the first break is at joint {joint}, {fmt(other)} elsewhere")
    low, both = rule(rows, joint, drawing)
    if low:
        law = ply_law(done[0], a.ply)
        p = float(np.prod([survival(one["share"][k], low[k], law) for k in drawing]))
        at = sum(1 for r in rows.values() if r["first"] and r["first"][0] == joint)
        print(f"members at joint {joint} with every drawing joint at least its lowest elsewhere "
              f"({', '.join(f'{k}: {low[k] / 1e6:.1f} MPa' for k in drawing)}): {both} of {at}; the Weibull "
              f"probability that a member draws all of those at least (m {law['modulus']:g}, scale "
              f"{law['scale'] / 1e6:.4g} MPa at {law['reference']:g} m): {p:.3f}; members elsewhere: "
              f"{len(rows) - at} of {len(rows)}")
        if a.figure and len(drawing) == 2:
            figure(rows, joint, drawing, low, a.figure)


if __name__ == "__main__":
    main()
