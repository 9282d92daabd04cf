"""tools/core_initiation.py against hand values: a made-up list of breaks in two bodies."""
import unittest

import core_initiation as ci

# Joints 0-4: tensile strengths; joints 1 and 3 draw a surface flaw.
TENSILE = [45e6, 106.8e6, 45e6, 80e6, 45e6]
FLAW = [0.0, 2e-4, 0.0, 1e-4, 0.0]
EVENTS = dict(body=[0, 2, 0, 0, 2, 0],
              time=[2e-5, 1.1e-4, 1.27e-5, 5e-5, 1.0e-4, 1.27e-5],
              x=[0.001, 0.0015, -0.0007, 0.03, 0.002, -0.05],
              y=[0.0150, 0.0030, 0.0170, 0.0134, 0.0020, 0.0136],
              joint=[0, 2, 1, 4, 3, 0])


class CoreInitiation(unittest.TestCase):
    def test_body_names_in_scene_order(self):
        scene = '[[bodies]]\nname = "top"\n[[bodies]]\nname = "pvb"\n[[bodies]]\nname = "bottom"\n'
        self.assertEqual(ci.body_names(scene), ["top", "pvb", "bottom"])

    def test_first_break_takes_the_earliest_and_the_first_listed_of_a_tie(self):
        # Body 0: rows 2 and 5 tie at 1.27e-5 s; row 2 comes first: joint 1, drawn.
        self.assertEqual(ci.first_break(EVENTS, 0, TENSILE, FLAW), (1.27e-5, -0.0007, 0.0170, 106.8e6, True))
        # Body 2: row 4 at 1.0e-4 s, joint 3, drawn.
        self.assertEqual(ci.first_break(EVENTS, 2, TENSILE, FLAW), (1.0e-4, 0.002, 0.0020, 80e6, True))
        self.assertIsNone(ci.first_break(EVENTS, 1, TENSILE, FLAW))
        # Without flaw shares nothing is drawn.
        self.assertFalse(ci.first_break(EVENTS, 0, TENSILE, [])[4])

    def test_top_breaks_count_those_away_from_the_impactor(self):
        # Body 0: four breaks; at |x| >= 10 mm rows 3 (x 30 mm, y 13.4) and 5 (x -50 mm, y 13.6).
        n, away, med = ci.top_breaks(EVENTS, 0)
        self.assertEqual((n, away), (4, 2))
        self.assertAlmostEqual(med, 0.0135)
        self.assertEqual(ci.top_breaks(EVENTS, 1), (0, 0, None))

    def test_until_keeps_the_breaks_up_to_its_time(self):
        e = ci.until(EVENTS, 5e-5)
        self.assertEqual(e["joint"], [0, 1, 4, 0])
        self.assertEqual(ci.first_break(e, 2, TENSILE, FLAW), None)
        self.assertEqual(ci.until(EVENTS, None), EVENTS)

    def test_cells(self):
        self.assertEqual(ci.cell_break(None), "none")
        self.assertEqual(ci.cell_break((1.0831e-4, 0.0015, 0.003017, 45e6, False)),
                         "0.1083 ms at y = 3.02 mm, 45.0 MPa (fixed strength)")


class CommandLine(unittest.TestCase):

    def test_an_option_where_the_page_goes_is_refused(self):
        # `--help` once became the output page's name.
        import contextlib, io, os, tempfile
        with tempfile.TemporaryDirectory() as t:
            cwd = os.getcwd()
            os.chdir(t)
            try:
                for bad in (["--bogus"], ["out.md", "flawless"], []):
                    with self.assertRaises(SystemExit) as e:
                        ci.main(list(bad))
                    self.assertIn("expected OUT.md LABEL=DIR", str(e.exception.code), bad)
                with contextlib.redirect_stdout(io.StringIO()) as printed:
                    ci.main(["--help"])
                self.assertIn("Where the glass plies", printed.getvalue())
                self.assertEqual(os.listdir(t), [])
            finally:
                os.chdir(cwd)


if __name__ == "__main__":
    unittest.main()
