#!/usr/bin/python3
"""What the band along the top ply's lower face follows (issue 27: meshes that do not choose the
crack path): the mesh's rows of horizontal joints, how the band's joints are loaded before they
break, and how fast it runs.

    /usr/bin/python3 tools/band_mode.py run [--only floor]      # the runs below (one thread each)
    /usr/bin/python3 tools/band_mode.py report [--doc docs/results/band-mode.md]

`run` takes FTG-ANG-weibull, strength seed 1 (a member with a band in the v2 ensemble, ending at
141 mm), at fine zones of 1 and 0.5 mm to 0.3 ms with frames every 5 and 10 us, and meshes the
beam at both sizes, with and without mesh_seed = 1, to 1 ns. `report` writes the page:
- the mesh: the top ply's horizontal joints (within 20 degrees of x) between |x| = 20 and 120
  mm, as metres of joint per metre of beam in bins of the height above the ply's lower face. A
  continuous straight row of horizontal edges at one height is about 1; a mesh without
  preferred directions spreads the same total evenly over the heights;
- per run, the band (crack_zones.band: the broken horizontal joints beyond |x| = 20 mm), its
  height above the face, and the height of the mesh's rows;
- the band joints' loading at the last frame before each breaks: the jumps x_B - x_A at the
  joint's midpoint in its current frame (opening o along the normal, slip s along the face, as
  systems/joint_law/joint_frame.h takes them), and how many are opened (o > |s|), slid (|s| >= o,
  o > 0) or slid while pressed (o <= 0). With f_s = f_t (the scenes' glasses) a joint's opening
  and slip peaks are equal (o_p = 2 h0 f_t / p, s_p = 2 h0 f_s / p), so |s| / o compares the
  two modes' demands directly (the Coulomb term raises s_p under compression);
- the band's front: its farthest broken joint on each side against time, and the mean speed
  over the front's growth (a straight-line fit), beside glass's wave speeds (plane stress, E =
  70 GPa, nu = 0.2, rho = 2500 kg/m^3).
"""
import argparse
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import crack_zones  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DOC_DIR = ROOT / "docs" / "results"
OUT = ROOT / "results" / "band-mode"
BIN = ROOT / "build"
BODIES = ("top", "pvb", "bottom", "impactor")
RUNS = {"1 mm": ("s1", 0.001, 5e-6), "0.5 mm": ("s1-h500", 0.0005, 1e-5)}
MESHES = {"1 mm, Gmsh's mesh": (0.001, 0, "moves"), "1 mm, mesh_seed 1": (0.001, 1, "moves"),
          "1 mm, mesh_seed 1, delaunay": (0.001, 1, "delaunay"),
          "1 mm, mesh_seed 1, delaunay, floor 0.8": (0.001, 1, "floor"),
          "0.5 mm, Gmsh's mesh": (0.0005, 0, "moves"), "0.5 mm, mesh_seed 1": (0.0005, 1, "moves"),
          "0.5 mm, mesh_seed 1, delaunay": (0.0005, 1, "delaunay"),
          "0.5 mm, mesh_seed 1, delaunay, floor 0.8": (0.0005, 1, "floor")}
JITTERED = ("top", "pvb", "bottom")
# The jitter kinds: mesh_seed's moves; the new triangulation as it was first run (no altitude
# floor, every interior node moved); the same with the defaults: the floor 0.8 and only the fine
# part's nodes moved (engine/setup/mesh_delaunay.h).
KINDS = {"moves": ["mesh_jitter=moves"],
         "delaunay": ["mesh_jitter=delaunay", "mesh_altitude_floor=0", "mesh_jitter_within=0"],
         "floor": ["mesh_jitter=delaunay", "mesh_altitude_floor=0.8", "mesh_jitter_within=2"]}
KIND_TEXT = {"delaunay": "`mesh_jitter = \"delaunay\"` with `mesh_altitude_floor = 0` and `mesh_jitter_within = 0` "
                         "(every interior node free to move)",
             "floor": "`mesh_jitter = \"delaunay\"` with the defaults `mesh_altitude_floor = 0.8` and "
                      "`mesh_jitter_within = 2` (only nodes spaced up to twice the smallest move)"}
# FTG-ANG-weibull's strength seeds at 1 mm on the new triangulation (1-6 as first built, 1-20 with
# its defaults), against the same seeds on Gmsh's mesh in docs/results/zone-edge.md: (folder,
# seeds, kind).
DELAUNAY = ("delaunay", 6, "delaunay")
FLOOR = ("floor", 20, "floor")  # its 20 members are also docs/results/ensembles-delaunay.md's
# FTG-FTG's strength seeds the same ways (1-3, 1-20), against its v2 ensemble on Gmsh's mesh.
DELAUNAY_FTG_FTG = ("delaunay", 3, "delaunay")
FLOOR_FTG_FTG = ("floor", 20, "floor")
# FTG-ANG's strength seeds 1-2 on the floored mesh at 0.5 mm: whether its bands follow the mesh.
FLOOR_H500 = ("floor-h500", 2, "floor", 0.0005)
INTRO = {
    "FTG-ANG": ("On Gmsh's mesh (`zone-edge.md`, the ensemble's row) seeds 1, 2, 3 and 6 have a band, ending at "
                "|x| = 141, 138, 138 and 138 mm; seed 1 here above, on that mesh, ends at the same 141 mm."),
    "FTG-FTG": ("On Gmsh's mesh the v2 ensemble has a band in 12 of its 20 members, 120-129 mm long "
                "(`ensembles/FTG-FTG.md`; which members, its table does not say)."),
}
BIN_WIDTH = 0.25e-3           # m of height per bin
ROW_X = (0.02, 0.12)          # m: |x| range of the row count (away from the cone, inside the zone)
E, NU, RHO = 70e9, 0.2, 2500.0


def wave_speeds():
    """Glass's P, S and Rayleigh speeds in plane stress (m/s); Rayleigh by Viktorov's fit."""
    cp = np.sqrt(E / (RHO * (1 - NU * NU)))
    cs = np.sqrt(E / (2 * (1 + NU) * RHO))
    return cp, cs, cs * (0.862 + 1.14 * NU) / (1 + NU)


def sizes(h):
    return [f"bodies.{b}.refine.0.size={h!r}" for b in BODIES]


def members_cmd(mk, d, n, kind, fine=0.001):
    """lg-impact's command for make-up mk's strength seeds 1..n at a fine zone `fine` (m) on a
    mesh of `kind`."""
    cmd = [str(BIN / "lg-impact"), mk, "--members", str(n), "--first-seed", "1", "--fine", repr(fine), "--end-time", "3e-4",
           "--checkpoint-every", "1e-4", "--jobs", "1", "--out-dir", str(OUT / d)]
    for b in JITTERED:
        cmd += ["--set", f"bodies.{b}.mesh_seed=1"] + sum((["--set", f"bodies.{b}.{kv}"] for kv in KINDS[kind]), [])
    return cmd


def run(only=None):
    """The meshes, then the runs (lg-impact keeps a finished member, so a rerun only continues);
    `only = "floor"` runs only the meshes and members with the altitude floor."""
    run_meshes()
    lg = BIN / "lg-impact"
    cmds = []
    if only != "floor":
        for label, (d, h, frames) in RUNS.items():
            cmds.append([str(lg), "FTG-ANG", "--members", "1", "--first-seed", "1", "--fine", repr(h), "--end-time", "3e-4",
                         "--checkpoint-every", "5e-5", "--jobs", "1", "--set", f"output.frames_every={frames!r}",
                         "--out-dir", str(OUT / d)])
        cmds += [members_cmd("FTG-ANG", *DELAUNAY), members_cmd("FTG-FTG", *DELAUNAY_FTG_FTG)]
        # The same FTG-FTG seeds on Gmsh's mesh, for the comparison seed by seed.
        cmds.append([str(lg), "FTG-FTG", "--members", str(DELAUNAY_FTG_FTG[1]), "--first-seed", "1", "--fine", "0.001",
                     "--end-time", "3e-4", "--checkpoint-every", "1e-4", "--jobs", "1", "--out-dir", str(OUT / "gmsh")])
    cmds += [members_cmd("FTG-ANG", *FLOOR), members_cmd("FTG-FTG", *FLOOR_FTG_FTG), members_cmd("FTG-ANG", *FLOOR_H500)]
    for cmd in cmds:
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def run_meshes():
    """Each mesh of MESHES, built by a run to 1 ns."""
    OUT.mkdir(parents=True, exist_ok=True)
    sh = BIN / "shatter"
    for name, (h, seed, kind) in MESHES.items():
        p = OUT / mesh_file(h, seed, kind)
        if not p.exists():
            sets = sizes(h) + [f"bodies.{b}.mesh_seed={seed}" for b in JITTERED] + \
                [f"bodies.{b}.{kv}" for b in JITTERED for kv in KINDS[kind]]
            cmd = [str(sh), "run", str(ROOT / "scenes/lg-beam/FTG-ANG.toml"), "-o", str(p), "--end-time", "1e-9", "--quiet"]
            subprocess.run(cmd + sum((["--set", s] for s in sets), []), check=True)


def mesh_file(h, seed, kind):
    return f"mesh-h{round(h * 1e6)}-m{seed}" + {"moves": "", "delaunay": "-delaunay", "floor": "-floor"}[kind] + ".h5"


def body_names(f):
    names = f["/mesh"].attrs["body_names"]
    return (names.decode() if isinstance(names, bytes) else names).split(",")


def finished(path):
    """Whether an ensemble member's result is complete (its .status says done)."""
    status = Path(path).with_suffix(".status")
    return status.exists() and status.read_text().startswith("done")


def first_breaks(path):
    """The first break time (s) of the top and the bottom ply of a result."""
    with h5py.File(path, "r") as f:
        fb, names = f["events/first_break_time"][:], body_names(f)
    return fb[names.index("top")], fb[names.index("bottom")]


def gmsh_member(mk, k):
    """Strength seed k of a make-up on Gmsh's mesh as run here: OUT/gmsh, or for FTG-ANG's seed 1
    the 1 mm run of RUNS."""
    if mk == "FTG-ANG" and k == 1:
        return OUT / RUNS["1 mm"][0] / "FTG-ANG-ensemble" / "member-0001.h5"
    return OUT / "gmsh" / f"{mk}-ensemble" / f"member-{k:04d}.h5"


def top_joints(f):
    """The top ply's body index, its lower face's y, and the top ply's glass joints (the discrete
    crack law, mesh/joint_law 0; its glass/PVB interface joints have law 1)."""
    top = body_names(f).index("top")
    nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
    nb = f["mesh/node_body"][:]
    face = nodes[nb == top, 1].min()
    return top, face, np.nonzero((nb[J[:, 0]] == top) & (f["mesh/joint_law"][:] == 0))[0]


def horizontal_joints(path):
    """The top ply's horizontal glass joints between |x| = ROW_X: their heights above the lower
    face (m) and lengths (m), and the ply's thickness."""
    with h5py.File(path, "r") as f:
        top, face, sel = top_joints(f)
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][sel]
        thick = nodes[f["mesh/node_body"][:] == top, 1].max() - face
    a, b = nodes[J[:, 0]], nodes[J[:, 1]]
    mid, d = 0.5 * (a + b), b - a
    ang = np.abs(np.arctan2(d[:, 1], d[:, 0]))
    ax = np.abs(mid[:, 0])
    keep = (np.minimum(ang, np.pi - ang) < crack_zones.HORIZONTAL) & (ax > ROW_X[0]) & (ax < ROW_X[1])
    return mid[keep, 1] - face, np.hypot(d[keep, 0], d[keep, 1]), thick


def per_metre(heights, lengths, lo, hi):
    """Metres of those joints per metre of beam with their height in [lo, hi)."""
    return float(lengths[(heights >= lo) & (heights < hi)].sum()) / (2 * (ROW_X[1] - ROW_X[0]))


def mesh_rows(path):
    """Metres of horizontal joint per metre of beam in each BIN_WIDTH of height above the top
    ply's lower face, between |x| = ROW_X."""
    hts, lens, thick = horizontal_joints(path)
    edges = np.arange(0.0, thick + BIN_WIDTH, BIN_WIDTH)
    return edges, np.array([per_metre(hts, lens, lo, hi) for lo, hi in zip(edges[:-1], edges[1:])])


def at_height(path, h):
    """The mesh's horizontal joints within +-0.3 h of height h (a first row lies at about 0.87
    of the element size), per metre of beam, and the mean of the same window over the ply's
    middle (3-5 mm above the face)."""
    half = 0.3 * h
    hts, lens, _ = horizontal_joints(path)
    middle = [per_metre(hts, lens, c - half, c + half) for c in np.arange(3e-3 + half, 5e-3, 2 * half)]
    return per_metre(hts, lens, h - half, h + half), float(np.mean(middle))


def frame_times(f):
    keys = sorted(f["frames"].keys())
    return keys, np.array([float(f["frames"][k].attrs["time"]) for k in keys])


def jumps(pos, nd):
    """Opening and slip at a joint's midpoint from its four nodes' positions (joint_frame.h)."""
    X, Y = pos[nd, 0], pos[nd, 1]
    tx, ty = (X[1] - X[0]) + (X[3] - X[2]), (Y[1] - Y[0]) + (Y[3] - Y[2])
    ln = np.hypot(tx, ty)
    ux, uy = tx / ln, ty / ln
    px, py = 0.5 * ((X[2] - X[0]) + (X[3] - X[1])), 0.5 * ((Y[2] - Y[0]) + (Y[3] - Y[1]))
    return px * uy - py * ux, px * ux + py * uy


def band_loading(path):
    """Each band joint's opening and slip (m) and its damage at the last frame before it broke,
    and its break time and midpoint x."""
    with h5py.File(path, "r") as f:
        top, _, glass = top_joints(f)
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
        bj, bb, bt = (f["events/joint_breaks/" + k][:] for k in ("joint", "body", "time"))
        keep = np.isin(bj, glass)
        bj, bb, bt = bj[keep], bb[keep], bt[keep]
        keys, times = frame_times(f)
        rows = []
        for j, t in zip(bj[bb == top], bt[bb == top]):
            a, b = nodes[J[j, 0]], nodes[J[j, 1]]
            d = b - a
            ang = abs(np.arctan2(d[1], d[0]))
            mx = 0.5 * (a[0] + b[0])
            if min(ang, np.pi - ang) >= crack_zones.HORIZONTAL or abs(mx) <= crack_zones.CONE:
                continue
            k = np.searchsorted(times, t) - 1   # the last frame before the break
            if k < 0:
                continue
            g = f["frames"][keys[k]]
            o, s = jumps(g["nodes/position"][:], J[j])
            rows.append(dict(t=t, x=mx, o=o, s=s, damage=float(g["joints/damage"][j]), lag=t - times[k],
                             drawn=float(f["mesh/joint_flaw_share"][j]) > 0, f_t=float(f["mesh/joint_tensile_strength"][j])))
    return rows


def modes(rows):
    """(opened, slid, slid while pressed) among the band joints."""
    op = sum(r["o"] > abs(r["s"]) for r in rows)
    pressed = sum(r["o"] <= 0 for r in rows)
    return op, len(rows) - op - pressed, pressed


def face_breaks(path):
    """Broken glass joints of the top ply beyond the cone with a node on its lower face (the
    slanted edges of the boundary layer's triangles), and all its broken glass joints there."""
    with h5py.File(path, "r") as f:
        top, face, glass = top_joints(f)
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
        bj, bb = f["events/joint_breaks/joint"][:], f["events/joint_breaks/body"][:]
    j = bj[(bb == top) & np.isin(bj, glass)]
    far = np.abs(0.5 * (nodes[J[j, 0], 0] + nodes[J[j, 1], 0])) > crack_zones.CONE
    on = np.isclose(nodes[J[j, 0], 1], face, atol=1e-9) | np.isclose(nodes[J[j, 1], 1], face, atol=1e-9)
    return int((far & on).sum()), int(far.sum())


def stress_profile(path, t, x0, x1, bands=((0, 1e-3), (1e-3, 2e-3), (3e-3, 5e-3))):
    """Mean triangle stresses (sxx, syy, sxy; Pa) of the top ply between x0 and x1 at the frame
    nearest t, in bands of height above its lower face; and that frame's time."""
    with h5py.File(path, "r") as f:
        top, face, _ = top_joints(f)
        T, tb = f["mesh/triangles"][:], f["mesh/triangle_body"][:]
        keys, times = frame_times(f)
        k = int(np.argmin(np.abs(times - t)))
        g = f["frames"][keys[k]]
        c = g["nodes/position"][:][T].mean(axis=1)
        S = g["triangles/stress"][:]
    sel = (tb == top) & (c[:, 0] > x0) & (c[:, 0] < x1)
    h = c[:, 1] - face
    return [S[sel & (h >= lo) & (h < hi)].mean(axis=0) for lo, hi in bands], float(times[k])


def profile_lines(path, rows, side, t=0.1e-3):
    """The ply's stresses 5-20 mm ahead of the band's front and 5-20 mm behind it at t."""
    xf = front_at(rows, side, t)
    if xf <= crack_zones.CONE:
        return [], None
    out, ahead = [], None
    for what, lo, hi in (("ahead of", xf + 5e-3, xf + 20e-3), ("behind", xf - 20e-3, xf - 5e-3)):
        a, b = sorted((side * lo, side * hi))
        prof, tf = stress_profile(path, t, a, b)
        if what == "ahead of":
            ahead = float(prof[0][2])
        cells = "; ".join(f"{name} {v[0] / 1e6:.1f}, {v[1] / 1e6:.1f}, {v[2] / 1e6:.1f}"
                          for name, v in zip(("0-1 mm", "1-2 mm", "3-5 mm"), prof))
        out.append(f"- {what} the {'+' if side > 0 else '-'}x front (at |x| = {xf * 1e3:.0f} mm) at {tf * 1e3:.3g} ms, "
                   f"|x| = {lo * 1e3:.0f}-{hi * 1e3:.0f} mm, the ply's mean sxx, syy, sxy (MPa) by height above the face: {cells}.")
    return out, ahead


def front_at(rows, side, t):
    """The band's farthest |x| on one side by time t (m; 0 before it starts)."""
    xs = [abs(q["x"]) for q in rows if np.sign(q["x"]) == side and q["t"] <= t]
    return max(xs) if xs else 0.0


def front(rows):
    """Per side (+1, -1): the band's front (the running farthest |x|) against time, and the mean
    speed of a straight-line fit of |x| against t over the joints that advanced it (m/s)."""
    out = {}
    for side in (1, -1):
        r = sorted((q for q in rows if np.sign(q["x"]) == side), key=lambda q: q["t"])
        far, pts = 0.0, []
        for q in r:
            if abs(q["x"]) > far:
                far = abs(q["x"])
                pts.append((q["t"], far))
        if len(pts) >= 3:
            t, x = np.array(pts).T
            out[side] = dict(speed=float(np.polyfit(t, x, 1)[0]), start=(t[0], x[0]), end=(t[-1], x[-1]), n=len(pts))
    return out


def worst_triangle(path):
    """The top ply's smallest triangle quality (mesh_jitter.h's q) and smallest altitude (m):
    the altitude sets the stable step."""
    with h5py.File(path, "r") as f:
        X, T = f["mesh/nodes"][:], f["mesh/triangles"][:][f["mesh/triangle_body"][:] == body_names(f).index("top")]
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    area2 = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))
    sides = np.stack([np.hypot(*(b - a).T), np.hypot(*(c - b).T), np.hypot(*(a - c).T)])
    q = 2 * np.sqrt(3) * area2 / (sides ** 2).sum(axis=0)
    return float(q.min()), float((area2 / sides.max(axis=0)).min())


def step_of(log):
    """The step a run took (its log's "dt = ... s"), or None."""
    if not Path(log).exists():
        return None
    for line in open(log):
        if "dt = " in line:
            return float(line.split("dt = ")[1].split()[0])
    return None


def row_table(meshes):
    """The rows of each mesh by height: a markdown table, first 3 mm and the ply's middle."""
    meshes = list(meshes)
    cols = [(lab, mesh_rows(p)) for lab, p in meshes]
    edges = cols[0][1][0]
    head = "| height above the lower face (mm) | " + " | ".join(lab for lab, _ in cols) + " |"
    lines = [head, "|---" * (len(cols) + 1) + "|"]
    for i in range(min(12, len(edges) - 1)):
        vals = " | ".join(f"{c[1][i]:.2f}" for _, c in cols)
        lines.append(f"| {edges[i] * 1e3:.2f}-{edges[i + 1] * 1e3:.2f} | {vals} |")
    mid = [(lab, float(np.mean(c[1][(c[0][:-1] >= 3e-3) & (c[0][:-1] < 5e-3)]))) for lab, c in cols]
    lines.append("| mean of the bins 3-5 mm | " + " | ".join(f"{v:.2f}" for _, v in mid) + " |")
    worst = [worst_triangle(p) for _, p in meshes]
    lines.append("| the top ply's smallest triangle quality | " + " | ".join(f"{q:.2f}" for q, _ in worst) + " |")
    lines.append("| its smallest altitude (mm), which sets the step | " + " | ".join(f"{h * 1e3:.3f}" for _, h in worst) + " |")
    return lines, dict(cols)


def figure(path, png, title, x=(0.06, 0.09), height=3e-3):
    """The top ply's glass joints near its lower face in a window of x (the mesh as built), the
    broken ones red, the horizontal intact ones darker: where the band runs against the rows."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    with h5py.File(path, "r") as f:
        top, face, glass = top_joints(f)
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
        bj, bb = f["events/joint_breaks/joint"][:], f["events/joint_breaks/body"][:]
    broken = np.isin(glass, bj[bb == top])
    a, b = nodes[J[glass, 0]], nodes[J[glass, 1]]
    mid = 0.5 * (a + b)
    win = (mid[:, 0] > x[0]) & (mid[:, 0] < x[1]) & (mid[:, 1] - face < height)
    d = b - a
    ang = np.abs(np.arctan2(d[:, 1], d[:, 0]))
    horiz = np.minimum(ang, np.pi - ang) < crack_zones.HORIZONTAL
    seg = np.stack([a, b], axis=1) - np.array([0.0, face])
    fig, ax = plt.subplots(figsize=(10, 2.6))
    for sel, colour, width in ((win & ~horiz & ~broken, "0.75", 0.5), (win & horiz & ~broken, "0.35", 0.8),
                               (win & broken, "red", 1.8)):
        ax.add_collection(LineCollection(seg[sel] * 1e3, colors=colour, linewidths=width))
    ax.set_xlim(x[0] * 1e3, x[1] * 1e3)
    ax.set_ylim(0, height * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("height above the lower face (mm)")
    ax.set_title(f"{title}: top ply's glass joints (dark: horizontal, red: broken by the run's end)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def breaks_figure(runs, png):
    """The top ply's broken glass joints by 0.3 ms, one panel per run (label, result), the ply's
    whole thickness over |x| < 170 mm."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 1.25 * len(runs) + 0.5), sharex=True, squeeze=False)
    for ax, (label, path) in zip(axes[:, 0], runs):
        m = crack_zones.top_ply_breaks(str(path))
        seg = (m["ends"] - np.array([0.0, m["face"]])) * 1e3
        ax.add_collection(LineCollection(seg, colors="red", linewidths=1.2))
        ax.set_xlim(-170, 170)
        ax.set_ylim(0, 8)
        ax.set_aspect(4.0)  # heights drawn four times their scale
        ax.set_ylabel("mm", fontsize=8)
        ax.set_title(label, fontsize=9)
    axes[-1, 0].set_xlabel("x (mm); height above the top ply's lower face (mm), drawn at 4 times the scale of x")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def run_section(label, d):
    path = next(Path(d).glob("FTG-ANG-ensemble/member-0001.h5"), None)
    if path is None:
        return [f"### {label}", "", f"not run ({d}/FTG-ANG-ensemble/member-0001.h5 missing)", ""], None
    m = crack_zones.top_ply_breaks(str(path))
    b = crack_zones.band(m)
    rows = band_loading(str(path))
    op, slid, pressed = modes(rows)
    ratio = [abs(r["s"]) / r["o"] for r in rows if r["o"] > 0]
    cp, cs, cr = wave_speeds()
    png = f"band-mode-{label.replace(' ', '')}.png"
    figure(str(path), str(DOC_DIR / png), f"FTG-ANG-weibull seed 1, {label}")
    lines = [f"### {label}", "", f"`{path.relative_to(ROOT)}`: {m['all_triangles']} triangles, to {m['end'] * 1e3:.3g} ms.", "",
             f"![{label}]({png})", ""]
    if b["far"] is None:
        return lines + ["No broken horizontal joint beyond |x| = 20 mm.", ""], dict(height=None)
    here, middle = at_height(str(path), b["height"])
    lines += [f"- band: {b['length'] * 1e3:.0f} mm of broken horizontal joints beyond |x| = 20 mm, the farthest at "
              f"|x| = {b['far'] * 1e3:.0f} mm ({b['t_far'] * 1e3:.3g} ms), median height above the face "
              f"{b['height'] * 1e3:.2f} mm. Within +-{0.3 * b['height'] * 1e3:.2f} mm of that height this mesh has {here:.2f} m of horizontal joint "
              f"per m of beam, against {middle:.2f} in the same window's mean over the ply's middle (3-5 mm).",
              f"- loading at the last frame before each break ({len(rows)} band joints, the frame "
              f"{np.median([r['lag'] for r in rows]) * 1e6:.1f} us before the break in the median): opened (o > |s|) "
              f"{op}, slid with o > 0 {slid}, slid while pressed (o <= 0) {pressed}; |s| / o where o > 0: median "
              + (f"{np.median(ratio):.2f} (quartiles {np.percentile(ratio, 25):.2f}, {np.percentile(ratio, 75):.2f})" if ratio else "-")
              + f"; damage already grown in {sum(r['damage'] > 0 for r in rows)}."]
    drawn = [r for r in rows if r["drawn"]]
    on_face, far = face_breaks(str(path))
    lines.append(f"- strengths: {len(drawn)} of the {len(rows)} band joints draw theirs (a share of the surface)"
                 + (f", {min(r['f_t'] for r in drawn) / 1e6:.0f}-{max(r['f_t'] for r in drawn) / 1e6:.0f} MPa" if drawn else "")
                 + f"; the rest keep {np.median([r['f_t'] for r in rows if not r['drawn']] or [np.nan]) / 1e6:.0f} MPa. "
                 f"Of the ply's {far} broken glass joints beyond |x| = 20 mm, {on_face} have a node on the lower face.")
    ts = [0.05e-3, 0.1e-3, 0.15e-3, 0.2e-3, 0.25e-3, 0.3e-3]
    lines.append("- the front's |x| (mm) at " + ", ".join(f"{t * 1e3:g}" for t in ts) + " ms: +x side "
                 + ", ".join(f"{front_at(rows, 1, t) * 1e3:.0f}" for t in ts) + "; -x side "
                 + ", ".join(f"{front_at(rows, -1, t) * 1e3:.0f}" for t in ts) + ".")
    fronts = front(rows)
    ahead = None
    if fronts:
        prof, ahead = profile_lines(str(path), rows, max(fronts, key=lambda k: fronts[k]["end"][1]))
        lines += prof
    for side, fr in sorted(fronts.items()):
        lines.append(f"- front on the {'+' if side > 0 else '-'}x side: from |x| = {fr['start'][1] * 1e3:.0f} mm at "
                     f"{fr['start'][0] * 1e3:.3g} ms to {fr['end'][1] * 1e3:.0f} mm at {fr['end'][0] * 1e3:.3g} ms "
                     f"({fr['n']} advances), mean speed {fr['speed']:.0f} m/s = {fr['speed'] / cr:.2f} c_R "
                     f"(c_R {cr:.0f}, c_S {cs:.0f}, c_P {cp:.0f} m/s).")
    return lines + [""], dict(height=b["height"], here=here, middle=middle, modes=(op, slid, pressed), n=len(rows),
                              face=face_band(m), far=b["far"], ahead_sxy=ahead)


def same_as_member_one():
    """Whether strength seed 1's run here gives the v2 ensemble member 1's first breaks (the
    committed table's 6 digits): the binary and scenes of these runs against the ensemble's."""
    import csv
    path = gmsh_member("FTG-ANG", 1)
    table = DOC_DIR / "ensembles" / "FTG-ANG-beam.csv"
    if not (path.exists() and table.exists()):
        return ""
    row = next(r for r in csv.DictReader(open(table)) if r["member"] == "1")
    mine = [float(f"{t * 1e3:.6g}") for t in first_breaks(path)]
    theirs = [float(row["first_break_top_ms"]), float(row["first_break_bottom_ms"])]
    return ("; strength seed 1's run above gives the same first breaks to the table's 6 digits" if mine == theirs
            else f"; strength seed 1's run above differs: {mine} ms against {theirs}")


def gmsh_face(mk, k):
    """The face band (m, face_band) of strength seed k on Gmsh's mesh, where it was run here
    (OUT/gmsh, or strength seed 1's run of RUNS for FTG-ANG); None where it was not."""
    path = gmsh_member(mk, k)
    if not finished(path):
        return None
    return face_band(crack_zones.top_ply_breaks(str(path)))


def members_section(d, n, kind, mk="FTG-ANG"):
    """A make-up's strength seeds 1..n on the new triangulation (of `kind`): each member's band."""
    title = "a mesh without rows" + (", its altitude floored" if kind == "floor" else "")
    lines = [f"## {mk}: the same strengths on {title}", "",
             f"{mk}-weibull, strength seeds 1-{n}, 1 mm, to 0.3 ms, with `mesh_seed = 1` and " + KIND_TEXT[kind]
             + " in the top ply, the PVB and the bottom ply (`results/band-mode/" + d + f"/{mk}-ensemble`). "
             + INTRO[mk], "",
             f"The first breaks on Gmsh's mesh are the v2 ensemble's members 1-{n} (`ensembles/{mk}-beam.csv`)"
             + (same_as_member_one() if mk == "FTG-ANG" else "") + ".", "",
             "| strength seed | triangles | band length (mm) | of which within 1.5 mm of the lower face (mm) | farthest band joint (mm) | its height above the face, median (mm) | top-ply joints broken beyond the fine zone (|x| > zone), farthest (mm) | first break top / bottom (ms) | on Gmsh's mesh | on Gmsh's mesh, within 1.5 mm of the face (mm) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    gmsh_rows = {}
    csv_path = DOC_DIR / "ensembles" / f"{mk}-beam.csv"
    if csv_path.exists():
        import csv
        gmsh_rows = {int(r["seed"]): r for r in csv.DictReader(open(csv_path))}
    found = []
    for k in range(1, n + 1):
        path = OUT / d / f"{mk}-ensemble" / f"member-{k:04d}.h5"
        status = path.with_suffix(".status")
        if status.exists() and status.read_text().startswith("failed"):
            why = status.read_text().split(": ", 1)[-1].strip()
            lines.append(f"| {k} | - | failed: {why[:300]} | - | - | - | - | - | - | - |")
            found.append((k, None, None, None, None))
            continue
        if not finished(path):
            lines.append(f"| {k} | - | {'not finished' if path.with_suffix('.out').exists() else 'not run'} | - | - | - | - | - | - | - |")
            continue
        m = crack_zones.top_ply_breaks(str(path))
        first = " / ".join(f"{t * 1e3:.4g}" for t in first_breaks(path))
        g = gmsh_rows.get(k)
        gface = gmsh_face(mk, k)
        gtext = f"{gface * 1e3:.0f}" if gface is not None else "-"
        before = f"{float(g['first_break_top_ms']):.4g} / {float(g['first_break_bottom_ms']):.4g}" if g else "-"
        b = crack_zones.band(m)
        near = face_band(m)
        out_x = np.abs(m["mid"][:, 0])
        beyond = out_x > m["zone"]
        farthest = float(out_x[beyond].max()) if beyond.any() else None
        outside = f"{int(beyond.sum())}" + (f", {farthest * 1e3:.0f}" if farthest else "")
        found.append((k, near, gface, (int(beyond.sum()), farthest, m["zone"], m["width"]),
                      b if b["far"] is not None and b["length"] >= crack_zones.BAND_MIN else None))
        if b["far"] is None or b["length"] < crack_zones.BAND_MIN:
            lines.append(f"| {k} | {m['all_triangles']} | {b['length'] * 1e3:.0f} | {near * 1e3:.0f} | - | - | {outside} | {first} | {before} | {gtext} |")
        else:
            lines.append(f"| {k} | {m['all_triangles']} | {b['length'] * 1e3:.0f} | {near * 1e3:.0f} | {b['far'] * 1e3:.0f} | "
                         f"{b['height'] * 1e3:.2f} | {outside} | {first} | {before} | {gtext} |")
    ens = OUT / d / f"{mk}-ensemble"
    dt_new, dt_ref = step_of(ens / "member-0001.log"), step_of(gmsh_member(mk, 1).with_suffix(".log"))
    if dt_new and dt_ref:
        lines += ["", f"Strength seed 1 steps at {dt_new:.4g} s on this mesh against {dt_ref:.4g} s on Gmsh's mesh "
                  f"({dt_ref / dt_new:.2f} times the steps; the row table's smallest altitudes)."]
    tag = "mesh_jitter = \"delaunay\"" + (", floor 0.8" if kind == "floor" else "")
    done = [(f"strength seed {k}, {tag}", ens / f"member-{k:04d}.h5") for k in range(1, n + 1)
            if finished(ens / f"member-{k:04d}.h5")]
    gmsh = gmsh_member("FTG-ANG", 1)
    if mk == "FTG-ANG" and done and gmsh.exists():
        png = "band-mode-breaks" + ("-floor" if kind == "floor" else "") + ".png"
        breaks_figure([("strength seed 1, Gmsh's mesh", gmsh)] + done[:3], DOC_DIR / png)
        lines += ["The top ply's broken glass joints by 0.3 ms:", "", f"![breaks]({png})", ""]
    return lines + [""], found


def face_band(m, within=1.5e-3):
    """Metres of the band's joints (crack_zones.band's) within `within` of the ply's lower face."""
    sel = m["horizontal"] & (np.abs(m["mid"][:, 0]) > crack_zones.CONE) & (m["mid"][:, 1] - m["face"] < within)
    return float(m["length"][sel].sum())


def findings(runs, members, ftg_ftg=(), floor=None):
    """What the runs show, from their figures (only what is there)."""
    out = ["## What it shows", ""]
    one, half = runs.get("1 mm"), runs.get("0.5 mm")
    for label, r in (("1 mm", one), ("0.5 mm", half)):
        if r and r.get("height") is not None:
            out.append(f"- At {label} the band lies {r['height'] * 1e3:.2f} mm above the face, where the mesh holds "
                       f"{r['here']:.2f} m of horizontal joint per m of beam against {r['middle']:.2f} in the same window "
                       "over the ply's middle.")
    if one and half and one.get("height") and half.get("height"):
        out.append(f"- Halving the element halves the band's height ({one['height'] * 1e3:.2f} to {half['height'] * 1e3:.2f} mm): "
                   "it runs in the mesh's first row of edges above the face (the row table: at 0.5-1.0 mm in the 1 mm "
                   "mesh, at 0.25-0.5 mm in the 0.5 mm mesh), wherever that row is.")
    for label, r in (("1 mm", one), ("0.5 mm", half)):
        if r and r.get("modes"):
            op, slid, pressed = r["modes"]
            out.append(f"- At {label}, {slid + pressed} of its {r['n']} joints had slid at least as far as they had opened "
                       f"at the last frame before they broke ({pressed} of them pressed shut)"
                       + (f"; 5-20 mm ahead of its front the intact ply's mean shear stress within 1 mm of the face was "
                          f"{abs(r['ahead_sxy']) / 1e6:.1f} MPa, against the row's 45 MPa strength." if r.get("ahead_sxy") is not None else "."))
    out += mesh_findings(one, members, ftg_ftg, DELAUNAY)
    out += mesh_findings(one, *floor, FLOOR) if floor else []
    out += half_mm_findings(one, half)
    return out + [""]


def half_mm_findings(one, half):
    """FLOOR_H500's members beside the same seeds at 1 mm on that mesh and seed 1 at 0.5 mm on
    Gmsh's (RUNS)."""
    d, n, kind, fine = FLOOR_H500
    rows = []
    for k in range(1, n + 1):
        p, p1 = (OUT / dd / "FTG-ANG-ensemble" / f"member-{k:04d}.h5" for dd in (d, FLOOR[0]))
        if not (finished(p) and finished(p1)):
            return []
        m, m1 = crack_zones.top_ply_breaks(str(p)), crack_zones.top_ply_breaks(str(p1))
        b, b1 = crack_zones.band(m), crack_zones.band(m1)
        t = first_breaks(p)
        rows.append(f"seed {k}: {b['length'] * 1e3:.0f} mm of horizontal breaks beyond |x| = 20 mm (at 1 mm: "
                    f"{b1['length'] * 1e3:.0f} mm" + (f", median {b1['height'] * 1e3:.2f} mm above the face" if b1["height"] else "")
                    + f"), {face_band(m) * 1e3:.0f} mm within 1.5 mm of the lower face, first breaks {t[0] * 1e3:.4g} / {t[1] * 1e3:.4g} ms")
    dt, dt_ref = step_of(OUT / d / "FTG-ANG-ensemble" / "member-0001.log"), step_of(OUT / RUNS["0.5 mm"][0] / "FTG-ANG-ensemble" / "member-0001.log")
    gm = f"; seed 1 on Gmsh's 0.5 mm mesh: a {half['face'] * 1e3:.0f} mm band {half['height'] * 1e3:.2f} mm above the face" if half and half.get("face") else ""
    return [f"- At {fine * 1e3:g} mm on the mesh with the defaults (`results/band-mode/{d}`): " + "; ".join(rows) + gm
            + (f". Its step {dt:.4g} s against {dt_ref:.4g} s on Gmsh's 0.5 mm mesh ({dt_ref / dt:.2f} times the steps)." if dt and dt_ref else ".")]


def mesh_findings(one, members, ftg_ftg, spec):
    """What the members on one kind of new triangulation show (spec: DELAUNAY or FLOOR)."""
    d, _, kind = spec
    name = "the mesh without rows (" + KIND_TEXT[kind] + ")"
    out = []
    ran = [(k, v) for k, v, _, _, _ in members if v is not None]
    if ran and one and one.get("face") is not None:
        out.append(f"- On {name} the broken horizontal joints within 1.5 mm of "
                   "the face measure " + ", ".join(f"{v * 1e3:.0f}" for _, v in ran) + " mm in strength seeds "
                   + ", ".join(str(k) for k, _ in ran) + f", against {one['face'] * 1e3:.0f} mm for seed 1 on Gmsh's mesh "
                   "(the figure above shows what breaks instead).")
    past = [(k, o) for k, v, _, o, _ in members if o is not None and o[0] > 0]
    if past:
        zone, width = past[0][1][2], past[0][1][3]
        out.append(f"- On that mesh the top ply breaks beyond the fine zone (|x| > {zone * 1e3:.0f} mm, its transition to "
                   f"the coarse size {width * 1e3:.0f} mm wide) in strength seeds " + ", ".join(str(k) for k, _ in past)
                   + ", out to " + ", ".join(f"{o[1] * 1e3:.0f}" for _, o in past) + " mm: there the zone does not "
                   "cover every crack.")
    upper = [(mk, k, b) for mk, rows in (("FTG-ANG", members), ("FTG-FTG", ftg_ftg)) for k, _, _, _, b in rows
             if b is not None and b["height"] > 4e-3]
    if upper:
        out.append(f"- On that mesh the bands (at least {crack_zones.BAND_MIN * 1e3:.0f} mm of horizontal breaks beyond |x| = 20 mm) "
                   "lie in the ply's upper half, near the impacted face, in " + ", ".join(f"{mk} seed {k}" for mk, k, _ in upper)
                   + ": " + ", ".join(f"{b['length'] * 1e3:.0f} mm at a median {b['height'] * 1e3:.2f} mm above the lower face, "
                                      f"out to {b['far'] * 1e3:.0f} mm" for _, _, b in upper)
                   + ". Whether that follows the mesh as the lower face's band did is not measured.")
    ran2 = [(k, v, g) for k, v, g, _, _ in ftg_ftg if v is not None]
    if ran2:
        out.append(f"- FTG-FTG on {name}: " + ", ".join(f"{v * 1e3:.0f}" for _, v, _ in ran2)
                   + " mm of horizontal joints within 1.5 mm of the face in strength seeds " + ", ".join(str(k) for k, _, _ in ran2)
                   + "; on Gmsh's mesh the same seeds: " + ", ".join(f"{g * 1e3:.0f}" if g is not None else "not run" for _, _, g in ran2)
                   + " mm (its v2 ensemble: bands of 120-129 mm in 12 of 20 members).")
    dt_new = step_of(OUT / d / "FTG-ANG-ensemble" / "member-0001.log")
    dt_ref = step_of(gmsh_member("FTG-ANG", 1).with_suffix(".log"))
    if dt_new and dt_ref:
        out.append(f"- What it costs: its worst triangle sets a step of {dt_new:.4g} s against "
                   f"{dt_ref:.4g} s on Gmsh's mesh, {dt_ref / dt_new:.2f} times the steps (the row table's smallest "
                   "altitudes)" + ("; the moves bound each node's triangles' quality, the new triangulation without "
                                   "the floor does not." if kind == "delaunay" else "."))
    refused = [k for k, v, _, _, _ in members if v is None]
    if refused:
        out.append(f"- Refused on {name}: strength seed " + ", ".join(map(str, refused)) + " (the table's "
                   "reason: the tempering stress alone damages a joint at rest, where Gmsh's mesh of the same seed ran). "
                   "Why that joint is damaged on this mesh and not on Gmsh's is not known from this run.")
    return out


def report(doc):
    meshes = [(lab, OUT / mesh_file(h, s, k)) for lab, (h, s, k) in MESHES.items()]
    meshes = [(lab, p) for lab, p in meshes if p.exists()]
    lines = ["# The band along the top ply's lower face: the mesh's rows", "",
             "Generated by `/usr/bin/python3 tools/band_mode.py report` from the runs of `tools/band_mode.py run` "
             "(what each column means: the tool's docstring).", "",
             "## The mesh's rows of horizontal joints", "",
             "Metres of horizontal joint (within 20 degrees of x) per metre of beam, in 0.25 mm bins of height above "
             "the top ply's lower face, between |x| = 20 and 120 mm (FTG-ANG, the scenes' 150 mm fine zone; Gmsh's "
             "Frontal-Delaunay mesh, `engine/setup/mesher.cpp`, then as each column says: mesh_seed's moves, or "
             "the moves of `mesh_jitter = \"delaunay\"` and the new triangulation):", ""]
    table, cols = row_table(meshes, ) if meshes else (["no meshes"], {})
    lines += table + [""]
    for lab, p in meshes:
        if "mesh_seed" in lab and lab.startswith("1 mm"):
            png = "band-mode-mesh-" + lab.replace(" ", "").replace(",", "-").replace("mesh_seed", "seed").replace(".", "") + ".png"
            figure(str(p), str(DOC_DIR / png), lab)
            lines += [f"![{lab}]({png})", ""]
    found = {}
    lines += ["## The band in FTG-ANG-weibull, strength seed 1, to 0.3 ms", ""]
    for label, (d, _, _) in RUNS.items():
        sec, res = run_section(label, OUT / d)
        lines += sec
        found[label] = res
    sec, members = members_section(*DELAUNAY)
    sec2, members2 = members_section(*DELAUNAY_FTG_FTG, mk="FTG-FTG")
    sec3, members3 = members_section(*FLOOR)
    sec4, members4 = members_section(*FLOOR_FTG_FTG, mk="FTG-FTG")
    lines += sec + sec2 + sec3 + sec4 + findings(found, members, members2, (members3, members4))
    Path(doc).write_text("\n".join(lines) + "\n")
    print(f"wrote {doc}")
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["run", "meshes", "report"])
    ap.add_argument("--only", choices=["floor"], help="run only the meshes and members with the altitude floor")
    ap.add_argument("--doc", default=str(ROOT / "docs" / "results" / "band-mode.md"))
    a = ap.parse_args()
    if a.what in ("run", "meshes"):
        run(a.only) if a.what == "run" else run_meshes()
        return 0
    report(a.doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
