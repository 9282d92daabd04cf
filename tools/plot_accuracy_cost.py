#!/usr/bin/python3
"""Error against wall time of the accuracy-cost sweep, with its Pareto front and the error floor:
the error is in floors (2 sd of each quantity over the mesh seeds), so below 1 it is not resolved.
Usage: plot_accuracy_cost.py TABLE.csv OUT.png  (Debian's /usr/bin/python3)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    pts = [(float(r["wall_s"]), float(r["largest_error"]), r["run"]) for r in rows]
    front, best = [], float("inf")
    for t, e, n in sorted(pts):
        if e < best:
            front.append((t, e))
            best = e
    fig, ax = plt.subplots(figsize=(6, 4))
    for t, e, n in pts:
        ax.scatter(t, max(e, 1e-6), color="C0")
        ax.annotate(n, (t, max(e, 1e-6)), fontsize=7)
    ax.plot([t for t, _ in front], [max(e, 1e-6) for _, e in front], color="C3", label="Pareto front")
    ax.axhline(1.0, color="0.4", linestyle="--", label="error floor (2 sd over the meshes)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("largest error against the reference (floors)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=80)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
