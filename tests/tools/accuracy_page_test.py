"""tools/accuracy_page.py's decisions against hand values, on a made-up study of four
configurations (1 and 0.5 mm, safeties 0.8 and 0.7) and five meshes at 0.5 mm, safety 0.8."""
import math
import unittest

import accuracy_page as ap


def row(fine, safety, seed, top, bottom=None):
    q = dict(first_break_top_us=top, first_break_bottom_us=bottom, first_break_top_lower_us=top, peak_force_kN=300.0)
    return dict(makeup="X", fine=fine, safety=safety, seed=seed, early=q, late=None, wall_s=100.0, wall_early_s=100.0)


ROWS = [row(0.001, 0.8, 0, 16.0, 5.0),        # the coarsest: the bottom ply first
        row(0.001, 0.7, 0, 15.5),
        row(0.0005, 0.8, 0, 10.0),
        row(0.0005, 0.7, 0, 12.5)]             # the reference
ROWS += [row(0.0005, 0.8, k, 10.0 + k) for k in (1, 2, 3)] + [row(0.0005, 0.8, 4, 14.0, 1.0)]
TIMING = [dict(makeup="X", fine=0.001, safety=0.7, rc=0, wall_seconds=60.0)]


class AccuracyPage(unittest.TestCase):
    def questions(self):
        return {q["question"]: q for q in ap.question_rows(ROWS, TIMING, "X", "early")}

    def test_configurations_cheapest_first_reference_last(self):
        self.assertEqual(ap.configurations(ROWS, "X", "early"),
                         [(0.001, 0.8), (0.001, 0.7), (0.0005, 0.8), (0.0005, 0.7)])

    def test_order_cheapest_with_the_references_order_and_runs(self):
        q = self.questions()["which ply breaks first"]
        self.assertEqual(q["reference"], "top first")
        self.assertEqual(q["cheapest"], (0.001, 0.7))   # 1 mm at 0.8 breaks the bottom ply first
        # 4 of 5 meshes top first: p (1 - p) = 0.16, n = 1.96^2 0.16 / 0.1^2 = 61.5 -> 62
        self.assertEqual(q["runs"], 62)
        self.assertEqual(q["seconds"], 60.0)

    def test_value_within_two_sd(self):
        q = self.questions()["first break, top ply (us after contact)"]
        # meshes 10..14: sd = sqrt(2.5) = 1.581, 2 sd = 3.162; 1 mm at 0.8 is 3.5 off the reference
        # 12.5 (outside), 1 mm at 0.7 is 3.0 off (inside)
        self.assertEqual(q["cheapest"], (0.001, 0.7))
        self.assertEqual(q["runs"], math.ceil((1.96 * math.sqrt(2.5) / 1.2) ** 2))   # 6.67 -> 7
        self.assertEqual(q["runs"], 7)

    def test_a_scatter_wider_than_the_mean_says_distribution(self):
        # Meshes at 1, 1, 1, 1 and 30 us: mean 6.8, sd 12.97 > mean.
        rows = [dict(r, early=dict(r["early"], first_break_top_us=v)) for r, v in
                zip(ROWS, [16.0, 15.5, 1.0, 1.0, 1.0, 1.0, 1.0, 30.0])]
        q = {q["question"]: q for q in ap.question_rows(rows, TIMING, "X", "early")}["first break, top ply (us after contact)"]
        self.assertIn("distribution", q["note"])
        self.assertNotIn("distribution", self.questions()["first break, top ply (us after contact)"]["note"])

    def test_none_at_the_reference_has_no_answer(self):
        q = self.questions()["first break, bottom ply (us after contact)"]
        self.assertIsNone(q["cheapest"])
        self.assertIn("none at the reference", q["note"])

    def test_contact_asks_for_the_long_runs(self):
        q = self.questions()["contact duration: until the force is zero for good (ms)"]
        self.assertIsNone(q["cheapest"])
        self.assertIn("5 ms", q["note"])

    def test_one_configuration_gives_no_table(self):
        self.assertEqual(ap.question_rows(ROWS[3:4], TIMING, "X", "early"), [])

    def test_late_stage_without_meshes_says_so(self):
        # Two 1 mm runs to 5 ms and no mesh seeds there: every question but the order and the
        # values says too few meshes; the peak force is not asked late.
        late = [dict(r, late=dict(r["early"], contact_ms=2.0)) if r["fine"] == 0.001 else r for r in ROWS]
        qs = {q["question"]: q for q in ap.question_rows(late, TIMING, "X", "late")}
        self.assertNotIn("peak impact force, raw (kN/m)", qs)
        self.assertIsNone(qs["contact duration: until the force is zero for good (ms)"]["cheapest"])
        self.assertIn("too few meshes", qs["contact duration: until the force is zero for good (ms)"]["note"])
        self.assertIn("too few meshes", qs["which ply breaks first"]["note"])

    def test_a_contact_to_the_runs_end_is_not_answered(self):
        # Every run's contact lasts 4.99 ms of 5 (within 1 % of the end): the reference says so and
        # no configuration is offered, though the meshes agree; at 4.9 ms (2 % short) they answer.
        for value, answered in ((4.99, False), (4.9, True)):
            late = [dict(r, late=dict(r["early"], contact_ms=value)) for r in ROWS]
            q = {q["question"]: q for q in ap.question_rows(late, TIMING, "X", "late")}[
                "contact duration: until the force is zero for good (ms)"]
            self.assertEqual(q["cheapest"] is not None, answered)
            if not answered:
                self.assertEqual(q["reference"], "at least 4.99 (to the run's end)")
                self.assertIn("asks for longer runs", q["note"])

    def test_the_floor_at_5_ms_falls_back_to_the_1_mm_meshes(self):
        # To 5 ms: the five 1 mm meshes (contact 4.0, 4.1, 4.2, 4.3, 4.4 ms: sd 0.158, 2 sd 0.316)
        # and one 0.5 mm run, the reference. At 4.3 ms the 1 mm base mesh (4.0) lies 0.3 off, inside
        # 2 sd; at 4.4 ms it lies 0.4 off, outside, so the cheapest is the reference itself.
        def late_row(fine, seed, contact):
            q = dict(first_break_top_us=10.0, first_break_bottom_us=None, first_break_top_lower_us=10.0, contact_ms=contact)
            return dict(makeup="X", fine=fine, safety=0.8, seed=seed, early=q, late=q, wall_s=100.0, wall_early_s=100.0)
        for ref, cheapest in ((4.3, (0.001, 0.8)), (4.4, (0.0005, 0.8))):
            rows = [late_row(0.001, k, 4.0 + 0.1 * k) for k in range(5)] + [late_row(0.0005, 0, ref)]
            self.assertEqual(ap.floor_fine(rows, "X", "late"), 0.001)
            qs = {q["question"]: q for q in ap.question_rows(rows, TIMING, "X", "late")}
            q = qs["contact duration: until the force is zero for good (ms)"]
            self.assertEqual(q["cheapest"], cheapest)
            self.assertEqual(q["floor"], "sd 0.158 (mean 4.2) at 1 mm")
            self.assertIn("the 1 mm meshes' spread", q["note"])
            self.assertIn("5 of 5 meshes at 1 mm", qs["which ply breaks first"]["floor"])
        # With three 0.5 mm meshes as well, the floor is theirs.
        rows += [late_row(0.0005, k, 4.4) for k in (1, 2)]
        self.assertEqual(ap.floor_fine(rows, "X", "late"), 0.0005)
        # Two meshes of each size: too few anywhere, and the floor is said to be the 0.5 mm one's.
        self.assertEqual(ap.floor_fine(rows[:2] + rows[5:7], "X", "late"), 0.0005)

    def test_unmeasured_time_is_none(self):
        q = self.questions()["peak impact force, raw (kN/m)"]
        self.assertEqual(q["cheapest"], (0.001, 0.8))   # every mesh 300: sd 0, the coarsest agrees
        self.assertIsNone(q["seconds"])


if __name__ == "__main__":
    unittest.main()
