"""tools/crack_zones.py's band (the top ply's crack along its lower face) against hand values."""
import unittest

import numpy as np

import crack_zones as cz


def breaks(segments, times, face=0.01):
    """A made-up top ply's broken joints: segments ((x0, y0), (x1, y1)) in m, their break times."""
    a = np.array([s[0] for s in segments], float)
    b = np.array([s[1] for s in segments], float)
    d = b - a
    ang = np.abs(np.arctan2(d[:, 1], d[:, 0]))
    return dict(mid=0.5 * (a + b), length=np.hypot(d[:, 0], d[:, 1]), time=np.array(times, float), face=face,
                horizontal=np.minimum(ang, np.pi - ang) < cz.HORIZONTAL)


class Band(unittest.TestCase):
    # A vertical cone crack under the impact (x = 0), then 3 horizontal joints 1 mm long at 0.8 mm
    # above the face, at x = 30, 60 and 90 mm, one 30 degrees off horizontal at 120 mm (not counted),
    # and a horizontal one inside the cone's 20 mm (not counted).
    M = breaks([((0.0, 0.01), (0.0, 0.018)),
                ((0.0295, 0.0108), (0.0305, 0.0108)), ((0.0595, 0.0108), (0.0605, 0.0108)),
                ((0.0895, 0.0108), (0.0905, 0.0108)),
                ((0.12, 0.0108), (0.12 + 0.001 * np.cos(np.pi / 6), 0.0108 + 0.001 * np.sin(np.pi / 6))),
                ((0.0095, 0.0108), (0.0105, 0.0108))],
               [1e-5, 2e-5, 5e-5, 9e-5, 1e-4, 1e-5])

    def test_length_end_height_and_time(self):
        b = cz.band(self.M)
        self.assertAlmostEqual(b["length"], 0.003, places=12)   # three 1 mm joints
        self.assertAlmostEqual(b["far"], 0.09, places=12)       # the one at 90 mm
        self.assertAlmostEqual(b["height"], 0.0008, places=12)  # 10.8 mm against the face at 10 mm
        self.assertEqual(b["t_far"], 9e-5)

    def test_until_keeps_the_earlier_breaks(self):
        b = cz.band(self.M, until=5e-5)
        self.assertAlmostEqual(b["length"], 0.002, places=12)
        self.assertAlmostEqual(b["far"], 0.06, places=12)

    def test_no_horizontal_break_gives_none(self):
        b = cz.band(breaks([((0.05, 0.01), (0.05, 0.011))], [1e-5]))
        self.assertEqual(b["length"], 0.0)
        self.assertIsNone(b["far"])


class PerPlyZones(unittest.TestCase):
    def test_a_break_is_outside_by_its_own_ply_s_zone(self):
        # Breaks at x = 0.2 (top), -0.2 (bottom), 0.4 (bottom) and 0.3 m (an interface joint, no
        # ply): the top ply is fine to 0.15 m, the bottom one over the whole beam (0.5 m), so the
        # top break and the interface one (judged by the top ply's zone) lie outside.
        x = np.array([0.2, -0.2, 0.4, 0.3])
        plies = {"top": np.array([1, 0, 0, 0], bool), "bottom": np.array([0, 1, 1, 0], bool)}
        zones = {"top": (0.15, 0.04), "bottom": (0.5, 0.04)}
        self.assertEqual(cz.outside(x, plies, zones).tolist(), [True, False, False, True])
        self.assertEqual(cz.zone_text(zones), "top 150 + 40, bottom 500 + 40")
        self.assertEqual(cz.zone_text({"top": (0.15, 0.04), "bottom": (0.15, 0.04)}), "150 + 40")

    def test_the_scene_drift_banner_names_each_ply_s_zone(self):
        # An ANG-FTG scene with the zones of before (both plies 150 mm): the generator now writes
        # the ANG ply over the whole beam, so the banner says so; with the zones of now, none.
        import lg_report

        def scene(top_half):
            body = "[[bodies]]\nname = \"{}\"\nmaterial = \"{}\"\n[[bodies.refine]]\nmin = [{}, 0.0]\nmax = [{}, 0.01]\nsize = 0.001\n"
            return ("[materials.ang.fracture]\nshear_friction = 0.9\n[materials.ftg.fracture]\nshear_friction = 0.9\n"
                    + body.format("top", "ang", -top_half, top_half) + body.format("bottom", "ftg", -0.15, 0.15))
        banner = lg_report.scene_drift_of_text(scene(0.15), "X")
        self.assertIn("X has the fine zones the top ply's |x| < 150 mm, the bottom ply's |x| < 150 mm", banner[0])
        self.assertIn("now writes the top ply's |x| < 500 mm, the bottom ply's |x| < 150 mm", banner[0])
        self.assertEqual(lg_report.scene_drift_of_text(scene(0.5), "X"), [])


if __name__ == "__main__":
    unittest.main()
