#!/usr/bin/python3
"""How many of a checkpoint's contact pairs reach the clip: the pair loop's box test
(systems/contact_force/potential.h, boxes_apart: the two boxes apart by more than 1e-9 of their
size), repeated here on the checkpoint's positions, and a separating-axis test after it (one of
the six edge normals holds the triangles apart by more than 1e-6 of the longest edge: tried in
the engine on 2026-12-24 and not kept, docs/performance.md); and the work behind them: the roles
taken and the edges that reach the clip, without the axis test and with it.

Usage: /usr/bin/python3 tools/contact_pairs.py RESULT.h5 CHECKPOINT.h5 [CHECKPOINT.h5 ...]
  RESULT.h5: the run's result (its mesh/triangles); each CHECKPOINT.h5 a checkpoint of that run.
"""
import sys

import h5py
import numpy as np


def _tests(px, py):
    """Per pair (positions (pairs, 6), the first triangle's nodes then the second's): whether the
    boxes are apart (boxes_apart) and whether the axis test holds the triangles apart."""
    lo_x, hi_x = px[:, :3].min(1), px[:, :3].max(1)
    lo_y, hi_y = py[:, :3].min(1), py[:, :3].max(1)
    mo_x, mi_x = px[:, 3:].min(1), px[:, 3:].max(1)
    mo_y, mi_y = py[:, 3:].min(1), py[:, 3:].max(1)
    gap = 1e-9 * np.max(np.stack([hi_x - lo_x, hi_y - lo_y, mi_x - mo_x, mi_y - mo_y]), 0)
    boxes_apart = (hi_x + gap < mo_x) | (mi_x + gap < lo_x) | (hi_y + gap < mo_y) | (mi_y + gap < lo_y)
    edges = [(t + e, t + (e + 1) % 3) for t in (0, 3) for e in range(3)]
    longest = np.max([(px[:, q] - px[:, p]) ** 2 + (py[:, q] - py[:, p]) ** 2 for p, q in edges], 0)
    apart = np.zeros(len(px), bool)
    for p, q in edges:
        nx, ny = py[:, q] - py[:, p], px[:, p] - px[:, q]
        d = nx[:, None] * px + ny[:, None] * py
        g = np.maximum(d[:, 3:].min(1) - d[:, :3].max(1), d[:, :3].min(1) - d[:, 3:].max(1))
        apart |= (g > 0) & (g * g > 1e-12 * longest * (nx * nx + ny * ny))
    return boxes_apart, apart


def positions(triangles, checkpoint):
    """The pairs' node positions, (pairs, 6) each: the first triangle's nodes, then the second's."""
    c = h5py.File(checkpoint, "r")
    x, y = c["state/nodes/x"][:], c["state/nodes/y"][:]
    nodes = np.concatenate([triangles[c["state/contact/a"][:]], triangles[c["state/contact/b"][:]]], 1)
    return x[nodes], y[nodes]


def counts(triangles, checkpoint):
    """(pairs, pairs whose boxes overlap, of those the pairs the axis test leaves out)."""
    box, apart = _tests(*positions(triangles, checkpoint))
    overlap = ~box
    return len(box), int(overlap.sum()), int((overlap & apart).sum())


def clips(triangles, checkpoint):
    """The pair force's work behind those tests: (roles, edges that reach the clip) over the pairs
    that pass the box test, first without the axis test, then with it. A role is one triangle's
    edges against the other (two per pair, taken where the target's area is positive); an edge
    reaches the clip unless both its ends lie outside one side of the target (by the role's
    own `tiny`)."""
    px, py = positions(triangles, checkpoint)
    box, left = _tests(px, py)
    out = []
    for sel in (~box, ~box & ~left):
        roles = reach = 0
        for C, T in (((0, 1, 2), (3, 4, 5)), ((3, 4, 5), (0, 1, 2))):
            t0, t1, t2 = T
            ta2 = (px[:, t1] - px[:, t0]) * (py[:, t2] - py[:, t0]) - (px[:, t2] - px[:, t0]) * (py[:, t1] - py[:, t0])
            on = sel & (ta2 > 0)
            roles += int(on.sum())
            for e in range(3):
                p, q = C[e], C[(e + 1) % 3]
                outside = np.zeros(len(px), bool)
                for k in range(3):
                    u, v = T[(k + 1) % 3], T[(k + 2) % 3]
                    l0 = (px[:, u] - px[:, p]) * (py[:, v] - py[:, p]) - (px[:, v] - px[:, p]) * (py[:, u] - py[:, p])
                    l1 = (px[:, u] - px[:, q]) * (py[:, v] - py[:, q]) - (px[:, v] - px[:, q]) * (py[:, u] - py[:, q])
                    outside |= (l0 < -ta2 * 2.0 ** -600) & (l1 < -ta2 * 2.0 ** -600)
                reach += int((on & ~outside).sum())
        out.append((roles, reach))
    return out


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    triangles = h5py.File(sys.argv[1], "r")["mesh/triangles"][:]
    for cp in sys.argv[2:]:
        n, overlap, left = counts(triangles, cp)
        (r0, c0), (r1, c1) = clips(triangles, cp)
        print(f"{cp}: {n} pairs, {overlap} pass the box test, the axis test leaves out {left} of them; "
              f"roles {r0} and edges reaching the clip {c0} without the axis test, {r1} and {c1} with it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
