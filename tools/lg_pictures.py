#!/usr/bin/python3
"""Pictures of one laminated glass beam result (written by lg-impact, or by hand).

Usage: /usr/bin/python3 tools/lg_pictures.py RESULT.h5 OUT_DIR [--times T1,T2,...]

Writes into OUT_DIR:
  force.png       impact force, absolute (kN per m of thickness) and normalised by its peak
  reference.png   max principal stress and acceleration at the reference points (first 0.3 ms
                  and the whole run)
  energy.png      every energy term and the balance error over time
  cracks_T.png    the impact zone at the frame nearest each time T: triangles coloured by
                  fragment (glass) or grey (PVB), broken glass joints in black, broken
                  interface joints in blue (Mode I dominant, W_I/W_II > 1, seed Eq 31) or
                  orange (Mode II dominant), torn PVB elements left out
  delamination_T.png  both interfaces along the whole beam at that frame: damage of every
                  interface joint and its failure mode
"""
import argparse
import os

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PolyCollection

DPI = 72


def frame_index(f):
    """(time, group name) of every frame, in time order."""
    out = [(float(f["frames"][k].attrs["time"]), k) for k in f["frames"].keys()]
    return sorted(out)


def plot_force(f, out):
    t = f["series/time"][:] * 1e3
    g = f["series/probes/impact"]
    F = np.hypot(g["force_x"][:], g["force_y"][:])
    peak = F.max() if F.size and F.max() > 0 else 1.0
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a.plot(t, F * 1e-3, lw=0.8)
    a.set_ylabel("impact force (kN/m)")
    a.set_title("impact force (per metre of thickness)")
    b.plot(t, F / peak, lw=0.8, color="C1")
    b.set_ylabel("F / F_peak")
    b.set_xlabel("time (ms)")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "force.png"), dpi=DPI)
    plt.close(fig)


def plot_reference(f, out):
    t = f["series/time"][:] * 1e3
    sensors = sorted(f["series/sensors"].keys())
    fig, axes = plt.subplots(2, 2, figsize=(10, 6))
    for name in sensors:
        g = f["series/sensors"][name]
        if "max_principal_stress" in g:
            for col in (0, 1):
                axes[0][col].plot(t, g["max_principal_stress"][:] * 1e-6, lw=0.7, label=name)
        if "acceleration_x" in g:
            a = np.hypot(g["acceleration_x"][:], g["acceleration_y"][:])
            for col in (0, 1):
                axes[1][col].plot(t, a * 1e-3, lw=0.7, label=name)
    early = t <= 0.3
    for row, label in ((0, "max principal stress (MPa)"), (1, "|acceleration| (km/s^2)")):
        axes[row][0].set_xlim(0, min(0.3, t[-1]))
        axes[row][0].set_ylabel(label)
        for col in (0, 1):
            axes[row][col].grid(alpha=0.3)
            axes[row][col].legend(fontsize=7)
            axes[row][col].set_xlabel("time (ms)")
    axes[0][0].set_title("first 0.3 ms")
    axes[0][1].set_title("whole run")
    del early
    fig.tight_layout()
    fig.savefig(os.path.join(out, "reference.png"), dpi=DPI)
    plt.close(fig)


def plot_energy(f, out):
    t = f["series/time"][:] * 1e3
    e = f["series/energy"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for k in e.keys():
        if k != "balance_error":
            a.plot(t, e[k][:], lw=0.8, label=k)
    a.set_ylabel("energy (J/m)")
    a.legend(fontsize=7, ncol=2)
    a.grid(alpha=0.3)
    ref = abs(e["kinetic"][0]) + np.abs(e["external_work"][:]).max()
    b.plot(t, e["balance_error"][:] / (ref if ref > 0 else 1.0), lw=0.8, color="C3")
    b.set_ylabel("balance error / input")
    b.set_xlabel("time (ms)")
    b.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=DPI)
    plt.close(fig)


def dead_triangles(f, time):
    if "events/tears/time" not in f:
        return np.zeros(0, dtype=int)
    tt = f["events/tears/time"][:]
    return f["events/tears/triangle"][:][tt <= time].astype(int)


def plot_frame(f, key, time, out, window):
    m = f["mesh"]
    names = m.attrs["body_names"]
    names = (names.decode() if isinstance(names, bytes) else names).split(",")
    tri = m["triangles"][:]
    tbody = m["triangle_body"][:]
    fr = f["frames"][key]
    x = fr["nodes/position"][:]
    frag = fr["triangles/fragment"][:] if "triangles/fragment" in fr else np.zeros(len(tri), dtype=int)
    alive = np.ones(len(tri), dtype=bool)
    alive[dead_triangles(f, time)] = False
    x0, x1, y0, y1 = window
    # Follow the beam's deflection: the window's bottom 3 mm below the laminate inside it (its
    # height kept). "Below the laminate" is its 1st percentile of node heights, not its lowest
    # node: a few fragments flung far below would otherwise take the window with them and leave
    # the beam above it (the 1 mm ANG-FTG picture at 5 ms showed only such fragments).
    lam = np.array([n in ("top", "pvb", "bottom") for n in names])
    ln = np.unique(tri[lam[tbody]].ravel())
    ln = ln[(x[ln, 0] > x0) & (x[ln, 0] < x1)]
    if ln.size:
        shift = min(0.0, np.percentile(x[ln, 1], 1.0) - 0.003 - y0)
        y0, y1 = y0 + shift, y1 + shift
    cen = x[tri].mean(axis=1)
    inside = (cen[:, 0] > x0) & (cen[:, 0] < x1) & (cen[:, 1] > y0) & (cen[:, 1] < y1) & alive
    glass_tri = np.array([n in ("top", "bottom") for n in names])[tbody]
    below = int(np.count_nonzero(glass_tri & alive & (cen[:, 0] > x0) & (cen[:, 0] < x1) & (cen[:, 1] <= y0)))
    pvb = np.array([n == "pvb" for n in names])[tbody]
    glass = np.array([n in ("top", "bottom") for n in names])[tbody]
    colours = np.full((len(tri), 4), (0.75, 0.75, 0.78, 1.0))
    # Fragments in tab20's greens, reds, purples, browns, pinks and olives: none of the blues
    # and oranges the delamination lines use, nor the cyans and greys near them.
    cmap = plt.get_cmap("tab20")
    palette = np.array([cmap(i) for i in (4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17)])
    colours[glass] = palette[(frag[glass].astype(np.int64) * 7) % len(palette)]
    colours[pvb] = (0.35, 0.35, 0.35, 1.0)
    fig, ax = plt.subplots(figsize=(10, 3.6))
    ax.add_collection(PolyCollection(x[tri[inside]] * 1e3, facecolors=colours[inside], edgecolors="none"))
    segs, cols = [], []
    if "joints" in m:
        J = m["joints"][:]
        law = m["joint_law"][:]
        broken = fr["joints/broken"][:].astype(bool)
        ratio = fr["joints/mode_ratio"][:] if "joints/mode_ratio" in fr else np.full(len(J), np.nan)
        a, b = x[J[:, 0]], x[J[:, 1]]
        mid = 0.5 * (a + b)
        near = (mid[:, 0] > x0) & (mid[:, 0] < x1) & (mid[:, 1] > y0) & (mid[:, 1] < y1) & broken
        for j in np.nonzero(near)[0]:
            segs.append([a[j] * 1e3, b[j] * 1e3])
            if law[j] == 0:
                cols.append("k")
            else:
                cols.append("tab:blue" if ratio[j] > 1 else "tab:orange")
    if segs:
        lw = [0.6 if c == "k" else 1.6 for c in cols]
        ax.add_collection(LineCollection(segs, colors=cols, linewidths=lw))
    ax.set_xlim(x0 * 1e3, x1 * 1e3)
    ax.set_ylim(y0 * 1e3, y1 * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"t = {time * 1e3:.3f} ms: fragments, broken joints (black), delamination Mode I (blue) / Mode II (orange)"
                 + (f"; {below} glass triangles below the window" if below else ""), fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"cracks_{time * 1e3:.3f}ms.png"), dpi=DPI)
    plt.close(fig)


def plot_delamination(f, key, time, out):
    m = f["mesh"]
    if "joints" not in m:
        return
    law = m["joint_law"][:]
    xn = law == 1
    if not xn.any():
        return
    fr = f["frames"][key]
    X = m["nodes"][:]
    J = m["joints"][:]
    mid = 0.5 * (X[J[:, 0]] + X[J[:, 1]])
    damage = fr["joints/damage"][:]
    broken = fr["joints/broken"][:].astype(bool)
    ratio = fr["joints/mode_ratio"][:] if "joints/mode_ratio" in fr else np.full(len(J), np.nan)
    ys = np.unique(np.round(mid[xn, 1], 6))
    fig, axes = plt.subplots(len(ys), 1, figsize=(10, 1.4 + 1.2 * len(ys)), sharex=True, squeeze=False)
    for ax, y in zip(axes[:, 0][::-1], ys):
        sel = xn & (np.abs(mid[:, 1] - y) < 1e-6)
        order = np.argsort(mid[sel, 0])
        xs = mid[sel, 0][order] * 1e3
        ax.plot(xs, damage[sel][order], lw=0.8, color="0.3", label="damage")
        b = broken[sel][order]
        r = ratio[sel][order]
        ax.scatter(xs[b & (r > 1)], np.ones((b & (r > 1)).sum()), s=6, color="tab:blue", label="broken, Mode I")
        ax.scatter(xs[b & ~(r > 1)], np.ones((b & ~(r > 1)).sum()), s=6, color="tab:orange", label="broken, Mode II")
        ax.set_ylim(-0.05, 1.1)
        ax.set_ylabel(f"y = {y * 1e3:.2f} mm", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7, ncol=3, loc="upper right")
    axes[0][0].set_title(f"interface damage at t = {time * 1e3:.3f} ms (mode per seed Eq 31)", fontsize=9)
    axes[-1][0].set_xlabel("x (mm)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"delamination_{time * 1e3:.3f}ms.png"), dpi=DPI)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("result")
    p.add_argument("out")
    p.add_argument("--times", default="2.5e-4,1e-3,2.5e-3,5e-3")
    p.add_argument("--window", default="-0.06,0.06,-0.004,0.024", help="x0,x1,y0,y1 of the crack pictures, m")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    import glob
    for old in glob.glob(os.path.join(a.out, "cracks_*ms.png")) + glob.glob(os.path.join(a.out, "delamination_*ms.png")):
        os.remove(old)  # pictures of an earlier call at other times
    window = [float(v) for v in a.window.split(",")]
    with h5py.File(a.result, "r") as f:
        plot_force(f, a.out)
        plot_reference(f, a.out)
        plot_energy(f, a.out)
        frames = frame_index(f)
        done = set()
        for want in (float(v) for v in a.times.split(",")):
            t, key = min(frames, key=lambda fk: abs(fk[0] - want))
            if want > frames[-1][0] and t != want:
                print(f"no frame at {want * 1e3:.4g} ms: the result's last frame, at {frames[-1][0] * 1e3:.4g} ms, "
                      "stands for it")
            if key in done:
                continue
            done.add(key)
            plot_frame(f, key, t, a.out, window)
            plot_delamination(f, key, t, a.out)
    print(f"pictures in {a.out}")


if __name__ == "__main__":
    main()
