"""tools/lg_beam_scenes.py against the scenes in the repository and against hand values."""
import os
import sys
import tempfile
import tomllib
import unittest

import lg_beam_scenes

SCENES = os.path.join(os.path.dirname(__file__), "..", "..", "scenes", "lg-beam")


def refine_half_width(scene, body):
    """The half-width in x of a body's first refine box."""
    b = next(b for b in scene["bodies"] if b["name"] == body)
    lo, hi = b["refine"][0]["min"][0], b["refine"][0]["max"][0]
    return (hi - lo) / 2


class BeamScenes(unittest.TestCase):
    def test_the_repository_scenes_are_the_generators_output(self):
        # Each scene says "change the generator, not this file": a hand edit, or a generator
        # change not written out, shows here as a file that differs.
        names = sorted(f for f in os.listdir(SCENES) if f.endswith(".toml"))
        self.assertEqual(len(names), 19)  # 7 make-ups, 6 -rs (not ANG-ANG), 6 -weibull
        for name in names:
            stem = name[:-len(".toml")]
            makeup = stem.replace("-weibull", "").replace("-rs", "")
            text = lg_beam_scenes.scene(makeup, residual=stem.endswith("-rs"), weibull=stem.endswith("-weibull"))
            with open(os.path.join(SCENES, name)) as f:
                self.assertEqual(f.read(), text, name)

    def test_the_fine_zones_against_hand_values(self):
        # Since 2026-12-25 an ANG or HSG ply and the PVB beside it are fine over the whole 1 m
        # beam (half-width 0.5 m); an FTG ply keeps |x| < 150 mm; FTG-FTG has no whole-beam body.
        ang_ftg = tomllib.loads(lg_beam_scenes.scene("ANG-FTG"))
        self.assertEqual([refine_half_width(ang_ftg, b) for b in ("top", "pvb", "bottom")], [0.5, 0.5, 0.15])
        ftg_hsg = tomllib.loads(lg_beam_scenes.scene("FTG-HSG", weibull=True))
        self.assertEqual([refine_half_width(ftg_hsg, b) for b in ("top", "pvb", "bottom")], [0.15, 0.5, 0.5])
        ftg_ftg = tomllib.loads(lg_beam_scenes.scene("FTG-FTG"))
        self.assertEqual([refine_half_width(ftg_ftg, b) for b in ("top", "pvb", "bottom")], [0.15, 0.15, 0.15])
        self.assertEqual(ang_ftg["bodies"][0]["refine"][0]["size"], 0.0005)

    def test_the_command_writes_every_scene(self):
        with tempfile.TemporaryDirectory() as out:
            argv, sys.argv = sys.argv, ["lg_beam_scenes.py", out]
            try:
                lg_beam_scenes.main()
            finally:
                sys.argv = argv
            self.assertEqual(sorted(os.listdir(out)), sorted(f for f in os.listdir(SCENES) if f.endswith(".toml")))


if __name__ == "__main__":
    unittest.main()
