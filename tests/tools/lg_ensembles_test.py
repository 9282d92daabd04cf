"""tools/lg_ensembles.py keeps a make-up's section when its runs are gone: a page written before
sections had files of their own is split by make-up, each section comes back verbatim, and its
row is recomputed from the members' table kept beside it (hand values below)."""
import io
import contextlib
import os
import sys
import shutil
import tempfile
import unittest

import lg_ensembles as le

HEADER = "member,seed,status,first_ply,first_break_top_ms,first_break_bottom_ms,first_episode_ms,contact_ms," \
         "peak_force_kN_per_m,peak_time_ms,fragments_top,fragments_bottom\n"


def table(plies):
    """A members' table: one row per member, 'failed' for a failed one, else the first ply."""
    out = HEADER
    for k, p in enumerate(plies, 1):
        status, ply = ("failed: refused", "") if p == "failed" else ("done", p)
        out += f"{k},{k},{status},{ply},0.01,0.1,0.2,0.2,300,0.015,1,1\n"
    return out


OLD_PAGE = ("# The beam as a probability (lg-impact --members)\n\nintro\n\n| table |\n\n"
            "## FTG-ANG\n\nsection of FTG-ANG\n\n![FTG-ANG histograms](ens/FTG-ANG.png)\n\n"
            "## FTG-FTG\n\nsection of FTG-FTG\n")


SCENE = """[time]
end = 5.0e-3
[materials.glass.fracture]
shear_friction = 0.9
[[bodies]]
name = "top"
shape = { type = "rectangle", min = [-0.5, 0.00952], max = [0.5, 0.01752] }
refine = [{ min = [-0.15, 0.0], max = [0.15, 0.02], size = 0.001, transition = 0.01 }]
[[bodies]]
name = "pvb"
[[bodies]]
name = "bottom"
"""


def write_member(path):
    """A member's result with what the page reads: its scene, two broken joints (top ply at
    x = 1 mm, 10 us, a joint keeping 45 MPa; bottom ply at x = 200 mm, 0.2 ms, drawn at 31 MPa),
    the impactor's force (contact from 0.01 to 0.6 ms), two frames and time.stop's end, 1.2 ms."""
    import h5py
    import numpy as np
    with h5py.File(path, "w") as f:
        f["meta/scene"] = np.bytes_(SCENE)
        f["/meta"].attrs["released_at"] = 1.2e-3
        f["mesh/nodes"] = np.array([[0.0, 0.012], [0.002, 0.012], [0.2, 0.004], [0.2, 0.006]])
        f["mesh/joints"] = np.array([[0, 1, 0, 0], [2, 3, 0, 0]], dtype=np.uint32)
        f["mesh/triangle_body"] = np.array([0, 2], dtype=np.uint32)
        f["/mesh"].attrs["body_names"] = "top,pvb,bottom"
        f["mesh/joint_flaw_share"] = np.array([0.0, 0.004])
        f["mesh/joint_tensile_strength"] = np.array([45e6, 31e6])
        for k, v in dict(body=[0, 2], time=[1e-5, 2e-4], x=[0.001, 0.2], y=[0.012, 0.005], joint=[0, 1]).items():
            f["events/joint_breaks/" + k] = np.array(v, dtype=np.uint32 if k in ("body", "joint") else float)
        t = np.arange(0.0, 1.2e-3 + 1e-9, 1e-5)
        f["series/time"] = t
        f["series/probes/impactor_total/force_x"] = np.zeros_like(t)
        f["series/probes/impactor_total/force_y"] = np.where((t > 1e-5) & (t < 6e-4), 3e5, 0.0)
        for k, at in enumerate([0.0, 1.2e-3]):
            f.create_group(f"frames/{k:06d}").attrs["time"] = at


def generate(src, out):
    """The page OUT/ens.md from the runs in src, as the command line would."""
    argv = sys.argv
    sys.argv = ["lg_ensembles.py", src, "--out", out, "--name", "ens"]
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            le.main()
    finally:
        sys.argv = argv


class KeptSections(unittest.TestCase):

    def test_the_seeds_contact_among_the_members_episodes(self):
        rows = [{"status": "done", "first_episode_ms": v, "contact_ms": v} for v in ("0.4", "1.2", "1.9", "2.5")] + \
               [{"status": "failed: refused", "first_episode_ms": "", "contact_ms": ""},
                {"status": "done", "first_episode_ms": "4.8", "contact_ms": "4.8"}]  # its gap would pass the end, 5 ms
        self.assertEqual(le.contact_sentence("FTG-FTG", rows, 5.0),
                         " The seed's measured contact: 2.04 ms is longer than 3 of the 4 members' first contact "
                         "episodes; 0.83 ms is longer than 1 of the 4 members' first contact episodes (theirs "
                         "0.4-2.5 ms, median 1.55 ms).")
        self.assertEqual(le.contact_sentence("HSG-HSG", rows, 5.0), "")
        self.assertEqual(le.contact_sentence("FTG-ANG", rows[4:], 5.0), "")
        self.assertEqual(le.contact_sentence("FTG-FTG", rows, 0.3), "")  # runs to 0.3 ms show no episode whole
    def test_the_first_gap_of_a_force_history(self):
        t = [0.01 * k for k in range(40)]  # ms
        f = [0, 0, 5, 9, 100, 0, 7, 50, 60] + [0] * 10 + [30, 40] + [0] * 19  # peak 100, low below 1
        # The dip at 0.05 ms lasts 0.01 ms (< 0.05): rattle. The gap from 0.09 ms lasts to the
        # return at 0.19 ms: 0.1 ms. The last one, from 0.21 ms, runs to the end: open, 0.18 ms.
        self.assertEqual(le.first_gap(t, f)[2], False)
        self.assertAlmostEqual(le.first_gap(t, f)[0], 0.09)
        self.assertAlmostEqual(le.first_gap(t, f)[1], 0.10)
        start, length, is_open = le.first_gap(t, f, min_ms=0.15)
        self.assertAlmostEqual(start, 0.21)
        self.assertAlmostEqual(length, 0.18)
        self.assertTrue(is_open)
        self.assertIsNone(le.first_gap(t, [0.0] * 40))

    def test_the_gap_sentence_splits_the_members_at_the_episode_gap(self):
        gaps = {1: (0.37, 0.15, False), 2: (0.44, 0.19, False), 3: (0.366, 0.2, True)}
        s = le.gap_sentence(gaps)
        self.assertIn("at 0.366-0.44 ms (median 0.37 ms) in 3 of 3 members", s)
        self.assertIn("In 2 the contact comes back after 0.15-0.19 ms", s)
        self.assertIn("In 1 the gap lasts at least 0.2 ms and the first episode ends at it; 1 of these runs ended "
                      "within that gap", s)
        self.assertIn("ends at the first of the impactor's gaps that reaches 0.2 ms", s)
        self.assertNotIn("comes back", le.gap_sentence({3: (0.366, 0.25, False)}))
        self.assertEqual(le.gap_sentence({}), "")
        cut = le.gap_sentence({1: (0.22, 0.06, False), 2: (0.25, 0.05, True)})
        self.assertIn("In 1 the contact comes back after 0.06-0.06 ms", cut)
        self.assertIn("In 1 the run ended within its first gap, 0.05-0.05 ms after it began", cut)

    def test_wilson_hand_values(self):
        # 3 of 10: centre (0.3 + 1.92/10) / 1.384, half-width 1.96 sqrt(0.021 + 0.00960) / 1.384 = 0.2477
        lo, hi = le.wilson(3, 10)
        self.assertAlmostEqual(lo, 0.1078, places=4)
        self.assertAlmostEqual(hi, 0.6032, places=4)
        # 0 of n and n of n end at 0 and 1 exactly (0 of 11 gave 2.8e-17, printed as such), the
        # other end z^2 / (n + z^2) from them.
        z2 = 1.959964 ** 2
        for n in range(1, 41):
            self.assertEqual(le.wilson(0, n)[0], 0.0)
            self.assertEqual(le.wilson(n, n)[1], 1.0)
            self.assertAlmostEqual(le.wilson(0, n)[1], z2 / (n + z2), places=12)

    def test_row_from_the_members_table(self):
        rows = [dict(status=s, first_ply=p) for s, p in
                [("done", "bottom")] * 3 + [("done", "top")] * 7 + [("failed: refused", "")]]
        b, failed = le.summary_of_rows(rows)
        self.assertEqual((b["members"], b["done"], b["bottom_first"], b["top_first"], failed), (11, 10, 3, 7, 1))
        self.assertAlmostEqual(b["p_bottom_first"], 0.3)  # over the done members, as beam.json
        self.assertAlmostEqual(b["p_bottom_first_ci95"][1], 0.6032, places=4)

    def test_the_seed_model_paragraph_says_where_the_intervals_meet(self):
        # Hand values: 0 of 20 gives the Wilson interval 0-0.161; the specimens' 3 of 3 gives
        # 0.439-1 (apart), 1 of 2 gives 0.0945-0.905 (they meet), 1 of 1 0.207-1 (apart);
        # FTG-HSG has no stated specimens and is left out.
        b = {"p_bottom_first_ci95": le.wilson(0, 20), "done": 20}
        rows = [(mk, b, 0) for mk in ["FTG-ANG", "FTG-FTG", "HSG-FTG", "FTG-HSG"]]
        # A make-up with no member finished yet (its interval None) is left out too.
        rows.append(("FTG-FTG", {"p_bottom_first_ci95": [None, None], "done": 0}, 0))
        text = le.seed_model_paragraph(rows)
        self.assertIn("always initiate[s] with the crushing cracks in the top layer", text)
        self.assertTrue(text.endswith("Here the members' interval and the specimens' do not overlap for "
                                      "FTG-ANG, HSG-FTG; they overlap for FTG-FTG."), text)

    def test_a_page_without_its_runs_keeps_its_sections(self):
        with tempfile.TemporaryDirectory() as t:
            out = os.path.join(t, "docs")
            os.makedirs(os.path.join(out, "ens"))
            with open(os.path.join(out, "ens.md"), "w") as f:
                f.write(OLD_PAGE)
            with open(os.path.join(out, "ens", "FTG-ANG-beam.csv"), "w") as f:
                f.write(table(["bottom"] * 3 + ["top"] * 7 + ["failed"]))
            with open(os.path.join(out, "ens", "FTG-FTG-beam.csv"), "w") as f:
                f.write(table(["top"] * 20))
            generate(os.path.join(t, "no-runs-here"), out)
            page = open(os.path.join(out, "ens.md")).read()
            self.assertIn("## FTG-ANG\n\nsection of FTG-ANG\n\n![FTG-ANG histograms](ens/FTG-ANG.png)\n", page)
            self.assertIn("## FTG-FTG\n\nsection of FTG-FTG\n", page)
            self.assertIn("| FTG-ANG | 10 of 11 | 1 | 3 | 0.3 (0.108-0.603) | 3 of 3 (0.439-1) |", page)
            self.assertIn("| FTG-FTG | 20 of 20 | 0 | 0 | 0 (0-0.161) | 1 of 2 (0.0945-0.905) |", page)
            self.assertIn("Here they overlap for FTG-ANG, FTG-FTG.", page)  # 0.108-0.603 meets 0.439-1
            self.assertIn("Kept from an earlier generation", page)
            self.assertIn("Not yet run to the end (no `beam.json` in", page)
            # A second generation reads the section files it wrote and gives the same page.
            generate(os.path.join(t, "no-runs-here"), out)
            self.assertEqual(open(os.path.join(out, "ens.md")).read(), page)

    def test_the_breaks_outside_the_fine_zone_against_hand_values(self):
        # Member 1 breaks at 10 and 40 mm; member 2 at 5, 160 (0.9 ms) and 284 mm (0.883 ms),
        # member 3 at 151 mm (1.2 ms); their first breaks (per ply) all inside |x| < 150 mm.
        # Member 4's break at 300 mm lies in a ply fine over the whole beam (half-width 500 mm).
        # Each break is (ms, |x| mm, outside its ply's zone): inside below 150 mm, and member 4's
        # 300 mm inside too.
        members = [(1, {"all": [(0.01, 10.0, False), (0.2, 40.0, False)], "first": [(0.01, 10.0, False)]}),
                   (2, {"all": [(0.01, 5.0, False), (0.9, 160.0, True), (0.883, 284.0, True)],
                        "first": [(0.01, 5.0, False), (0.13, 78.0, False)]}),
                   (3, {"all": [(0.02, 3.0, False), (1.2, 151.0, True)], "first": [(0.02, 3.0, False)]}),
                   (4, {"all": [(0.02, 3.0, False), (0.5, 300.0, False)], "first": [(0.02, 3.0, False)]})]
        text = le.zone_sentence(members, "|x| >= 150 mm")
        self.assertIn("(|x| >= 150 mm, the coarse mesh", text)
        self.assertIn("in 2 of 4 members, 3 joints in all, the farthest at 284 mm, the earliest at 0.883 ms", text)
        self.assertIn("within 78 mm of the impact in every member", text)
        self.assertEqual(le.zone_sentence(members[:1], "x"), "- breaks outside the fine zone (x, `tools/crack_zones.py`): none in 1 members.")
        self.assertEqual(le.zone_sentence(members[3:], "x"), "- breaks outside the fine zone (x, `tools/crack_zones.py`): none in 1 members.")
        # With the zones' half-widths: member 1's 40 mm break in a 150 mm zone is 110 mm inside its
        # edge, nearer than its 10 mm one (140 mm); member 4's 300 mm break lies in a whole-beam zone.
        near = [(1, {"all": [(0.01, 10.0, False, 150.0), (0.2, 40.0, False, 150.0)], "first": []}),
                (4, {"all": [(0.5, 300.0, False, 500.0)], "first": []})]
        self.assertTrue(le.zone_sentence(near, "x").endswith(
            "none in 2 members; the break nearest a zone's edge lies at 40 mm, 110 mm inside it."))
        members[2][1]["first"].append((1.2, 151.0, True))
        self.assertIn("outside it in 1 member, so", le.zone_sentence(members, "x"))
        self.assertEqual(le.zone_where({"top": 0.15, "bottom": 0.15}), "|x| >= 150 mm")
        self.assertEqual(le.zone_where({"top": 0.15, "bottom": 0.5}), "the top ply's |x| >= 150 mm; none in the bottom ply")

    def test_zone_line_judges_each_break_by_its_own_plys_zone(self):
        # The top ply fine at |x| < 150 mm, the bottom ply over the whole beam: the bottom ply's
        # break at 300 mm is inside, the top ply's at -200 mm outside, and a break of neither ply
        # (an interface joint, at 160 mm) is judged by the top ply's zone, so outside.
        g = {"zones": {"top": [0.15, 0.04], "bottom": [0.5, 0.04]},
             "time": [1e-5, 2e-4, 3e-4, 4e-4], "x": [0.002, 0.3, -0.2, 0.16],
             "plies": {"top": [True, False, True, False], "bottom": [False, True, False, False]}}
        text = le.zone_line({1: g})
        self.assertIn("(the top ply's |x| >= 150 mm; none in the bottom ply, the coarse mesh", text)
        self.assertIn("in 1 of 1 members, 2 joints in all, the farthest at 200 mm, the earliest at 0.300 ms", text)
        self.assertIn("within 300 mm of the impact in every member", text)  # the bottom ply's first, inside its zone
        g["plies"]["bottom"][1] = False
        g["plies"]["top"][1] = True  # now the 300 mm break is the top ply's: outside, and the sentence says 300 mm
        self.assertIn("3 joints in all, the farthest at 300 mm", le.zone_line({1: g}))

    def test_the_page_is_the_same_once_the_members_results_are_gone(self):
        # One FTG-ANG member with a result of its own (a synthetic one: two plies, one broken
        # joint in each, the bottom one at x = 200 mm, outside the 150 mm fine zone, on a drawn
        # strength of 31 MPa): the page written with the result there, then again with only its
        # kept digest (member-0001.page.json), is the same page, and it says what the result says.
        with tempfile.TemporaryDirectory() as t:
            d = os.path.join(t, "runs", "FTG-ANG-ensemble")
            os.makedirs(d)
            write_member(os.path.join(d, "member-0001.h5"))
            with open(os.path.join(d, "member-0001.status"), "w") as f:
                f.write("done 10.0\n")
            with open(os.path.join(d, "beam.csv"), "w") as f:
                f.write(HEADER + "1,1,done,top,0.01,0.2,0.9,1.2,300,0.015,2,3\n")
            with open(os.path.join(d, "beam.json"), "w") as f:
                f.write('{"members": 1, "done": 1, "top_first": 1, "bottom_first": 0, "p_bottom_first": 0, '
                        '"p_bottom_first_ci95": [0, 0.79], "quantities": {}}')
            with open(os.path.join(d, "ensemble.txt"), "w") as f:
                f.write("members 1\nend_time 0.005\n")
            out = os.path.join(t, "docs")
            generate(os.path.join(t, "runs"), out)
            page = open(os.path.join(out, "ens.md")).read()
            self.assertIn("1 of 1 members, 1 joints in all, the farthest at 200 mm, the earliest at 0.200 ms", page)
            self.assertIn("bottom ply: the first broken joint draws its strength in 1 of 1 members (its drawn tensile "
                          "strength 31-31 MPa", page)
            self.assertIn("top ply: the first broken joint draws its strength in 0 of 1 members; in the other 1 it is a "
                          "joint that keeps tensile_strength.", page)  # the scene has no flawless interior
            self.assertIn("at most to 5 ms", page)  # no --end-time: the scene's time.end
            self.assertIn("1 members ended so, at 1.2-1.2 ms", page)
            os.remove(os.path.join(d, "member-0001.h5"))
            shutil.rmtree(out)
            generate(os.path.join(t, "runs"), out)
            self.assertEqual(open(os.path.join(out, "ens.md")).read(), page)

    def test_a_flawless_glass_is_every_strength_tables(self):
        fl = '[materials.ftg.fracture.strength]\ninterior = "flawless"\n'
        self.assertTrue(le.flawless_glass(fl + '[materials.ang.fracture.strength]\ninterior = "flawless"\n'))
        self.assertFalse(le.flawless_glass(fl + '[materials.ang.fracture.strength]\ndistribution = "weibull"\n'))
        self.assertFalse(le.flawless_glass('[materials.steel]\ndensity = 7850.0\n'))

    def test_an_unknown_option_is_refused_and_writes_nothing(self):
        # `--help` once wrote the default page from a results directory named "--help".
        with tempfile.TemporaryDirectory() as t:
            argv = sys.argv
            for bad in (["--bogus"], [t, "--outdir", t], [t, t]):
                sys.argv = ["lg_ensembles.py"] + bad + ["--out", t, "--name", "ens"]
                try:
                    with self.assertRaises(SystemExit) as e, contextlib.redirect_stdout(io.StringIO()):
                        le.main()
                finally:
                    sys.argv = argv
                self.assertIn("unexpected argument", str(e.exception.code), bad)
            self.assertFalse(os.path.exists(os.path.join(t, "ens.md")))
            sys.argv = ["lg_ensembles.py", "--help"]
            try:
                with contextlib.redirect_stdout(io.StringIO()) as printed:
                    le.main()
            finally:
                sys.argv = argv
            self.assertIn("usage: lg_ensembles.py", printed.getvalue())


if __name__ == "__main__":
    unittest.main()
