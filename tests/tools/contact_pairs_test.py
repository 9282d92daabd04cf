"""tools/contact_pairs.py against hand-built pairs: boxes apart, boxes overlapping with the two
triangles held apart along a diagonal, and two overlapping triangles."""
import os
import tempfile
import unittest

import h5py
import numpy as np

import contact_pairs as cp


class ContactPairsAgainstHandPairs(unittest.TestCase):
    def test_box_test_and_axis_test(self):
        d = 0.01
        xy = [(0, 0), (1, 0), (0, 1),                          # A: the lower-left half of the unit square
              (1 + d, d), (1 + d, 1 + d), (d, 1 + d),          # B: the upper half moved off the diagonal by d
              (5, 0), (6, 0), (5, 1),                          # C: far to the right (boxes apart)
              (0.1, 0.1), (1.1, 0.1), (0.1, 1.1)]              # D: A moved by 0.1 (overlapping A)
        with tempfile.TemporaryDirectory() as t:
            result, checkpoint = os.path.join(t, "r.h5"), os.path.join(t, "r.checkpoint.h5")
            with h5py.File(result, "w") as f:
                f["mesh/triangles"] = np.arange(12, dtype=np.uint32).reshape(4, 3)
            with h5py.File(checkpoint, "w") as f:
                f["state/nodes/x"] = np.array([p[0] for p in xy], float)
                f["state/nodes/y"] = np.array([p[1] for p in xy], float)
                f["state/contact/a"] = np.array([0, 0, 0], np.uint32)
                f["state/contact/b"] = np.array([1, 2, 3], np.uint32)
            tri = h5py.File(result, "r")["mesh/triangles"][:]
            # A-B: boxes [0, 1]^2 and [d, 1 + d]^2 overlap, the diagonal's normal holds them 2 d / sqrt(2)
            # apart (far above 1e-6 of the longest edge, sqrt(2)); A-C: boxes apart; A-D: overlapping.
            self.assertEqual(cp.counts(tri, checkpoint), (3, 2, 1))
            # Roles and clips (by hand): A-B's six edges each lie outside the other's hypotenuse side,
            # so its two roles reach no clip; A-D reaches three (A's hypotenuse, and D's lower and left
            # edges from their corner inside A). The axis test leaves out A-B's two roles.
            self.assertEqual(cp.clips(tri, checkpoint), [(4, 3), (2, 3)])


if __name__ == "__main__":
    unittest.main()
