"""tools/band_mode.py's measures against hand values: a joint's opening and slip from its four
nodes, the count of opened, slid and pressed joints, and the band front's speed."""
import unittest

import numpy as np

import band_mode as bm


class BandMode(unittest.TestCase):
    def test_jumps_of_a_horizontal_joint(self):
        # Side A (i0, i1) along +x at y = 0; side B (j0, j1) moved by (+2, -3) um: the unit tangent
        # is +x, the normal (uy, -ux) = (0, -1) outward of A, so o = -(-3) = 3 um, s = 2 um.
        pos = np.array([[0.0, 0.0], [1e-3, 0.0], [2e-6, -3e-6], [1e-3 + 2e-6, -3e-6]])
        o, s = bm.jumps(pos, np.array([0, 1, 2, 3]))
        self.assertAlmostEqual(o, 3e-6, delta=1e-12)
        self.assertAlmostEqual(s, 2e-6, delta=1e-12)

    def test_jumps_follow_a_rotated_joint(self):
        # The same joint turned by 90 degrees: the jumps are frame quantities, so unchanged.
        pos = np.array([[0.0, 0.0], [1e-3, 0.0], [2e-6, -3e-6], [1e-3 + 2e-6, -3e-6]])
        rot = pos @ np.array([[0.0, 1.0], [-1.0, 0.0]])
        o, s = bm.jumps(rot, np.array([0, 1, 2, 3]))
        self.assertAlmostEqual(o, 3e-6, delta=1e-12)
        self.assertAlmostEqual(s, 2e-6, delta=1e-12)

    def test_modes(self):
        rows = [dict(o=3.0, s=1.0), dict(o=1.0, s=-2.0), dict(o=-1.0, s=0.5), dict(o=0.0, s=0.0)]
        self.assertEqual(bm.modes(rows), (1, 1, 2))  # o = 0 counts as pressed

    def test_front_speed_of_a_steady_band(self):
        # Joints breaking at 25, 30, ..., 100 mm, one every 10 us: 500 m/s; a later joint behind
        # the front does not advance it, and the other side has too few advances for a fit.
        rows = [dict(x=0.025 + 0.005 * k, t=1e-5 * k) for k in range(16)]
        rows += [dict(x=0.05, t=2e-4), dict(x=-0.03, t=1e-5), dict(x=-0.031, t=2e-5)]
        fr = bm.front(rows)
        self.assertAlmostEqual(fr[1]["speed"], 500.0, delta=1e-6)
        self.assertEqual(fr[1]["n"], 16)
        self.assertNotIn(-1, fr)
        self.assertAlmostEqual(bm.front_at(rows, 1, 5.5e-5), 0.05)

    def test_wave_speeds(self):
        cp, cs, cr = bm.wave_speeds()
        self.assertAlmostEqual(cp, (70e9 / (2500 * 0.96)) ** 0.5, delta=1e-9)
        self.assertAlmostEqual(cs, (70e9 / (2.4 * 2500)) ** 0.5, delta=1e-9)
        self.assertLess(cr, cs)

    def test_per_metre(self):
        # 0.4 m of joints in the window over the 0.2 m of beam the count spans (two sides of 0.1 m).
        h = np.array([0.1e-3, 0.8e-3, 0.9e-3, 2e-3])
        ln = np.array([1.0, 0.3, 0.1, 5.0])
        self.assertAlmostEqual(bm.per_metre(h, ln, 0.5e-3, 1e-3), 0.4 / 0.2)


if __name__ == "__main__":
    unittest.main()
