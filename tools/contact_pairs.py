#!/usr/bin/python3
"""How many of a checkpoint's contact pairs reach the clip: the pair loop's box test
(systems/contact_force/potential.h, boxes_apart: the two boxes apart by more than 1e-9 of their
size) and the separating-axis test after it (triangles_apart: one of the six edge normals holds
the triangles apart by more than 1e-6 of the longest edge), repeated here on the checkpoint's
positions.

Usage: /usr/bin/python3 tools/contact_pairs.py RESULT.h5 CHECKPOINT.h5 [CHECKPOINT.h5 ...]
  RESULT.h5: the run's result (its mesh/triangles); each CHECKPOINT.h5 a checkpoint of that run.
"""
import sys

import h5py
import numpy as np


def counts(triangles, checkpoint):
    """(pairs, pairs whose boxes overlap, of those the pairs the axis test leaves out)."""
    c = h5py.File(checkpoint, "r")
    x, y = c["state/nodes/x"][:], c["state/nodes/y"][:]
    a, b = c["state/contact/a"][:], c["state/contact/b"][:]
    nodes = np.concatenate([triangles[a], triangles[b]], 1)  # (pairs, 6): the first triangle's, then the second's
    px, py = x[nodes], y[nodes]
    lo_x, hi_x = [f(px[:, :3], 1) for f in (np.min, np.max)]
    lo_y, hi_y = [f(py[:, :3], 1) for f in (np.min, np.max)]
    mo_x, mi_x = [f(px[:, 3:], 1) for f in (np.min, np.max)]
    mo_y, mi_y = [f(py[:, 3:], 1) for f in (np.min, np.max)]
    gap = 1e-9 * np.max(np.stack([hi_x - lo_x, hi_y - lo_y, mi_x - mo_x, mi_y - mo_y]), 0)
    boxes_apart = (hi_x + gap < mo_x) | (mi_x + gap < lo_x) | (hi_y + gap < mo_y) | (mi_y + gap < lo_y)
    edges = [(t + e, t + (e + 1) % 3) for t in (0, 3) for e in range(3)]
    longest = np.max([(px[:, q] - px[:, p]) ** 2 + (py[:, q] - py[:, p]) ** 2 for p, q in edges], 0)
    apart = np.zeros(len(a), bool)
    for p, q in edges:
        nx, ny = py[:, q] - py[:, p], px[:, p] - px[:, q]
        d = nx[:, None] * px + ny[:, None] * py
        g = np.maximum(d[:, 3:].min(1) - d[:, :3].max(1), d[:, :3].min(1) - d[:, 3:].max(1))
        apart |= (g > 0) & (g * g > 1e-12 * longest * (nx * nx + ny * ny))
    overlap = ~boxes_apart
    return len(a), int(overlap.sum()), int((overlap & apart).sum())


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    triangles = h5py.File(sys.argv[1], "r")["mesh/triangles"][:]
    for cp in sys.argv[2:]:
        n, overlap, left = counts(triangles, cp)
        print(f"{cp}: {n} pairs, {overlap} pass the box test, the axis test leaves out {left} of them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
