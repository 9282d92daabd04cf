"""tools/ensembles_index.py against hand values."""
import os
import tempfile
import unittest

import ensembles_index

HEAD = ("member,seed,status,first_ply,first_break_top_ms,first_break_bottom_ms,first_episode_ms,contact_ms,"
        "peak_force_kN_per_m,peak_time_ms,fragments_top,fragments_bottom\n")
SECTION = """## FTG-ANG

Ensemble definition (`ensemble.txt`):

    scene results/scenes-v11/FTG-ANG-weibull.toml
    first_seed 1
    end_time -1
    set time.stop.probe=impactor_total
    set time.stop.zero_for=2e-4
    set time.step_bound=assembled
    mesh_seeds

Members done: 3 of 4.
"""


class EnsemblesIndex(unittest.TestCase):
    def test_a_row_from_the_committed_table_and_definition(self):
        with tempfile.TemporaryDirectory() as docs:
            os.makedirs(os.path.join(docs, "ensembles-v11"))
            open(os.path.join(docs, "ensembles-v11.md"), "w").write("# page\n")
            open(os.path.join(docs, "ensembles-v11", "FTG-ANG.md"), "w").write(SECTION)
            # Members 1-3 done (one bottom first), member 4 not run. Medians: top 0.02, bottom
            # 0.11, first episode 1.3 ms.
            open(os.path.join(docs, "ensembles-v11", "FTG-ANG-beam.csv"), "w").write(
                HEAD + "1,1,done,top,0.01,0.12,1.2,1.2,370,0.015,4,1\n"
                       "2,2,done,bottom,0.03,0.10,1.3,1.3,371,0.015,5,2\n"
                       "3,3,done,top,0.02,0.11,1.5,1.5,372,0.015,6,1\n"
                       "4,4,not run,,,,,,,,,\n")
            text = ensembles_index.index(docs)
        lo, hi = ensembles_index.wilson(1, 3)
        self.assertIn(f"| [ensembles-v11](ensembles-v11.md) | FTG-ANG | 3 of 4 | 1 | 0.333 ({lo:.3g}-{hi:.3g}) | "
                      "3 of 3 (0.439-1) | 0.02 | 0.11 | 1.3 | until the impactor has had no force for 0.2 ms; "
                      "assembled step bound; a mesh per member |", text)

    def test_no_member_done_gives_no_share(self):
        rows = [dict(status="not run", first_ply="", first_break_top_ms="", first_break_bottom_ms="",
                     first_episode_ms="")]
        self.assertTrue(ensembles_index.row("ensembles-v11", "HSG-FTG", rows, []).startswith(
            "| [ensembles-v11](ensembles-v11.md) | HSG-FTG | 0 of 1 | - | - | 1 of 1 (0.207-1) | - | - | - |"))

    def test_a_fixed_end_cuts_the_episode(self):
        defn = ensembles_index.definition("Ensemble definition (`ensemble.txt`):\n\n    end_time 0.0003\n"
                                          "    set bodies.top.refine.0.size=0.001\n\nMembers done\n")
        self.assertEqual(defn, [("end_time", "0.0003"), ("set", "bodies.top.refine.0.size=0.001")])
        self.assertEqual(ensembles_index.setting(defn), "to 0.3 ms; element step bounds; one mesh")
        rows = [dict(status="done", first_episode_ms="0.29"), dict(status="done", first_episode_ms="0.25")]
        # A 0.3 ms end marks a median at or above 0.285 ms: the two members' 0.27 ms is not marked,
        # the first member's 0.29 ms alone is.
        self.assertEqual(ensembles_index.median_ms(rows, "first_episode_ms", 0.3), "0.27")
        self.assertEqual(ensembles_index.median_ms(rows[:1], "first_episode_ms", 0.3), "0.29 (cut by the end)")

    def test_versions_in_order(self):
        pages = ["ensembles-v10", "ensembles-delaunay", "ensembles", "ensembles-v1", "ensembles-v8"]
        self.assertEqual(sorted(pages, key=ensembles_index.version_key),
                         ["ensembles-v1", "ensembles", "ensembles-v8", "ensembles-v10", "ensembles-delaunay"])


if __name__ == "__main__":
    unittest.main()
