"""tools/convergence_report.py's comparisons against hand values: the scenes before against the
scenes now as two distributions over meshes (default_change_table), and a variant of the base
run against it in units of the pooled sd of both forms' meshes (step_bound_table)."""
import math
import unittest

import convergence_report as cr


def analysis(seeds):
    return {"X": {"early": {k: dict(seeds=v) for k, v in seeds.items()}}}


class DefaultChange(unittest.TestCase):
    def cells(self, before, after):
        rows = cr.default_change_table(analysis(before), {"X midpoint": analysis(after)["X"]}, "X")
        return {r.split(" | ")[0].lstrip("| "): r.split(" | ")[1:] for r in rows[2:]}

    def test_means_sds_and_z(self):
        # before 1, 2, 3: mean 2, sd 1; after 4, 6: mean 5, sd sqrt(2) = 1.414
        c = self.cells({"peak_force_kN": [1.0, 2.0, 3.0]}, {"peak_force_kN": [4.0, 6.0]})
        row = c[cr.LABEL["peak_force_kN"]]
        self.assertEqual(row[0], "2, 1 (3)")
        self.assertEqual(row[1], "5, 1.41 (2)")
        self.assertEqual(row[2], "+3")
        pooled = math.sqrt((1 + 2) / 2)            # 1.2247: change / pooled = 2.449
        se = math.sqrt(1 / 3 + 2 / 2)              # 1.1547: z = 2.598
        self.assertEqual(row[3], f"{3 / pooled:+.2f}")
        self.assertEqual(row[4].rstrip(" |"), f"{3 / se:+.2f}")

    def test_a_quantity_that_does_not_always_occur_is_counted(self):
        c = self.cells({"first_break_bottom_us": [None, 5.0, None]}, {"first_break_bottom_us": [None, None]})
        row = c[cr.LABEL["first_break_bottom_us"]]
        self.assertEqual(row[:2], ["occurs on 1 of 3", "occurs on 0 of 2"])

    def test_a_make_up_missing_from_either_side_gives_no_table(self):
        self.assertEqual(cr.default_change_table(analysis({"peak_force_kN": [1.0, 2.0]}), {}, "X"), [])


def run(seed, value, viscous=None):
    r = dict(makeup="X", fine=0.0005, safety=0.8, seed=seed, pn=None, early=dict(peak_force_kN=value), late=None)
    if viscous:
        r["viscous"] = viscous
    return r


class VariantAgainstTheBase(unittest.TestCase):
    def test_change_over_the_pooled_sd_of_both_forms_meshes(self):
        rows = [run(0, 10.0), run(1, 12.0), run(2, 14.0)]                      # lagged: sd 2
        variants = [run(0, 11.0, "midpoint"), run(1, 11.0, "midpoint"), run(2, 15.0, "midpoint")]  # sd 2.309
        out = cr.step_bound_table(rows, variants, "X", field="viscous", value="midpoint", names=("lagged", "midpoint"))
        line = next(r for r in out if r.startswith("| " + cr.LABEL["peak_force_kN"]))
        cells = [c.strip() for c in line.strip("|").split("|")]
        self.assertEqual(cells[1:4], ["10", "11", "+1"])
        self.assertEqual(cells[4], "12, 2 (3 runs)")
        self.assertEqual(cells[5], "12.3, 2.31 (3 runs)")
        pooled = math.sqrt((4 + 16 / 3) / 2)       # sd 2 and sqrt(16 / 3)
        self.assertEqual(cells[6], f"{1 / pooled:+.2f}")


class Verdict(unittest.TestCase):
    def test_an_order_near_zero_is_not_convergence(self):
        # ANG-FTG's broken length at 1, 0.5, 0.25 mm (study v3, midpoint): changes 0.0425 and 0.043,
        # beyond 2 sd (0.0258) of the meshes: order log2(0.0425 / 0.043) < 0.
        text, order = cr.verdict([0.0825, 0.125, 0.168], [0.125, 0.137, 0.155, 0.14, 0.128])
        self.assertTrue(text.startswith("not converged: the change per refinement does not shrink"), text)
        self.assertLess(order, 0.5)

    def test_order_one(self):
        # 1, 1.5, 1.75: changes 0.5 and 0.25, order 1; the meshes' sd 0.01 puts 0.25 beyond 2 sd.
        text, order = cr.verdict([1.0, 1.5, 1.75], [1.5, 1.51, 1.49])
        self.assertEqual(text, "converging, observed order 1.00; last change 14 %")
        self.assertAlmostEqual(order, 1.0)


class VariantsOfTheMidpointSeries(unittest.TestCase):
    def test_one_run_of_a_variant_measured_in_the_series_sd(self):
        # The midpoint series: base 10 on mesh 0, meshes 10, 12, 14 (sd 2); the share variant has
        # one run (13, mesh 0), so its own spread is "-" and the change 3 is measured in sd 2 alone.
        # The assembled step's run (9) and the run with both (16) get sections of their own.
        mid = [run(0, 10.0, "midpoint"), run(1, 12.0, "midpoint"), run(2, 14.0, "midpoint")]
        share, bound, both = run(0, 13.0, "midpoint"), run(0, 9.0, "midpoint"), run(0, 16.0, "midpoint")
        share["share"] = both["share"] = 0.9
        bound["bound"] = both["bound"] = "assembled"
        self.assertTrue(all(cr.midpoint_variant(r) for r in (share, bound, both)))
        self.assertFalse(any(cr.midpoint_variant(r) for r in mid))
        md = cr.midpoint_variant_sections(mid, [both, bound, share], 3e-4)
        heads = [k for k, line in enumerate(md) if line.startswith("## ")]
        self.assertEqual([md[k] for k in heads], [
            "## The midpoint series with the exact energy's pre-peak share 0.9 (stage A10)",
            "## The midpoint series with the stable step of the assembled mesh (stage A11)",
            "## The midpoint series with both: the pre-peak share 0.9 and the assembled step (stage A11)"])
        self.assertIn("1.8 times lower", md[2])
        self.assertEqual(md[4], "### X at 0.5 mm, to 0.3 ms (the sd of the meshes at 0.5 mm)")

        def cells(k):
            line = next(r for r in md[heads[k]:] if r.startswith("| " + cr.LABEL["peak_force_kN"]))
            return [c.strip() for c in line.strip("|").split("|")][1:]
        self.assertEqual(cells(0), ["10", "13", "+3", "12, 2 (3 runs)", "-", "+1.50"])
        self.assertEqual(cells(1), ["10", "9", "-1", "12, 2 (3 runs)", "-", "-0.50"])
        self.assertEqual(cells(2), ["10", "16", "+6", "12, 2 (3 runs)", "-", "+3.00"])
        self.assertFalse(any("to 5 ms" in line for line in md))  # no run has reached 5 ms

    def test_a_variant_at_5_ms_is_measured_in_the_sd_of_the_meshes_there(self):
        # At 5 ms: the base 1 mm run 100, its meshes at 1 mm 100, 104 (sd 2.83; no 0.5 mm meshes
        # there, so late_spread_fine gives 1 mm), the assembled step's 1 mm run 102: +2 / 2.83.
        def late(seed, value, fine=0.001):
            r = run(seed, 0.0, "midpoint")
            r["fine"], r["late"] = fine, dict(contact_ms=value)
            return r
        mid = [late(0, 100.0), late(1, 104.0)]
        var = late(0, 102.0)
        var["bound"] = "assembled"
        md = cr.midpoint_variant_sections(mid, [var], 3e-4)
        self.assertIn("### X at 1 mm, to 5 ms (the sd of the meshes at 1 mm)", md)
        line = next(r for r in md if r.startswith("| " + cr.LABEL["contact_ms"]))
        cells = [c.strip() for c in line.strip("|").split("|")][1:]
        self.assertEqual(cells, ["100", "102", "+2", "102, 2.83 (2 runs)", "-", f"{2 / math.sqrt(8):+.2f}"])

    def test_a_variant_without_runs_keeps_its_section_of_the_earlier_page(self):
        # The page holds the A10 section (runs gone) and nothing of C9; a C9 run at 1 mm to 5 ms
        # gets its own section, A10's comes back verbatim marked kept, A11's (on neither) is absent.
        import tempfile
        from pathlib import Path
        a10 = "## The midpoint series with the exact energy's pre-peak share 0.9 (stage A10)"
        with tempfile.TemporaryDirectory() as d:
            page = Path(d) / "p.md"
            page.write_text(f"# T\n\n{a10}\n\nold words\n\n| a | b |\n\n## Other\n\nx\n")
            mid = [run(0, 0.0, "midpoint")]
            mid[0]["fine"], mid[0]["late"] = 0.001, dict(contact_ms=4.95)
            span = dict(mid[0], span=0.5, late=dict(contact_ms=4.80))
            self.assertTrue(cr.midpoint_variant(span))
            md = cr.midpoint_variant_sections(mid, [span], 3e-4, page=page)
        heads = [line for line in md if line.startswith("## ")]
        self.assertEqual(heads, [a10, "## The midpoint series with the fine zone over the whole beam (stage C9)"])
        self.assertEqual(md[:6], [a10, "", cr.KEPT, "", "old words", ""])
        line = next(r for r in md if r.startswith("| " + cr.LABEL["contact_ms"]))
        self.assertEqual([c.strip() for c in line.strip("|").split("|")][1:4], ["4.95", "4.8", "-0.15"])


    def test_a_variant_keeps_the_tables_of_the_earlier_page_it_does_not_make_again(self):
        # The page's C9 section has a 1 mm and a 0.5 mm table; now only the 1 mm run is there: the
        # 1 mm table is made anew, the 0.5 mm one comes back verbatim, marked once, and a second
        # generation from the page written so gives the same lines.
        import tempfile
        from pathlib import Path
        c9 = "## The midpoint series with the fine zone over the whole beam (stage C9)"
        with tempfile.TemporaryDirectory() as d:
            page = Path(d) / "p.md"
            page.write_text(f"# T\n\n{c9}\n\nwords\n\n### X at 1 mm, to 5 ms\n\n| old 1 mm |\n\n"
                            "### X at 0.5 mm, to 0.3 ms\n\n| old 0.5 mm |\n| row 2 |\n\n## Other\n\nx\n")
            mid = [run(0, 0.0, "midpoint")]
            mid[0]["fine"], mid[0]["late"] = 0.001, dict(contact_ms=4.95)
            span = dict(mid[0], span=0.5, late=dict(contact_ms=4.80))
            md = cr.midpoint_variant_sections(mid, [span], 3e-4, page=page)
            self.assertNotIn("| old 1 mm |", md)
            i = md.index("### X at 0.5 mm, to 0.3 ms")
            self.assertEqual(md[i:i + 6], ["### X at 0.5 mm, to 0.3 ms", "", cr.KEPT_TABLE, "", "| old 0.5 mm |", "| row 2 |"])
            self.assertEqual(md.count(cr.KEPT_TABLE), 1)
            page.write_text("# T\n\n" + "\n".join(md) + "\n")
            self.assertEqual(cr.midpoint_variant_sections(mid, [span], 3e-4, page=page), md)

    def test_a_1_mm_variant_is_measured_in_the_1_mm_meshes_once_two_have_run(self):
        # 1 mm meshes 10 and 14 (sd 2.83) to 0.3 ms, 0.5 mm meshes 10, 12, 14 (sd 2): the 1 mm
        # variant's 13 against the base 10 is +3 / 2.83; with one 1 mm mesh, +3 / 2.
        def at(seed, value, fine):
            r = run(seed, value, "midpoint")
            r["fine"] = fine
            return r
        half = [at(k, v, 0.0005) for k, v in ((0, 10.0), (1, 12.0), (2, 14.0))]
        var = dict(at(0, 13.0, 0.001), span=0.5)
        for one_mm, sd, where in (([at(0, 10.0, 0.001), at(1, 14.0, 0.001)], math.sqrt(8), "1 mm"),
                                  ([at(0, 10.0, 0.001)], 2.0, "0.5 mm")):
            md = cr.midpoint_variant_sections(half + one_mm, [var], 3e-4)
            self.assertIn(f"### X at 1 mm, to 0.3 ms (the sd of the meshes at {where})", md)
            line = next(r for r in md if r.startswith("| " + cr.LABEL["peak_force_kN"]))
            self.assertEqual([c.strip() for c in line.strip("|").split("|")][-1], f"{3 / sd:+.2f}")


class WholeBeamFineZone(unittest.TestCase):
    def test_the_span_case_widens_every_jittered_body_s_box_to_the_whole_beam(self):
        import convergence as cv
        scene = """[[bodies]]\nname = "top"\n[[bodies.refine]]\nmin = [-0.15, 0.00952]\nmax = [0.15, 0.01752]
[[bodies]]\nname = "impactor"\n[[bodies.refine]]\nmin = [-0.012, 0.0175]\nmax = [0.012, 0.0225]
[[bodies]]\nname = "bottom"\n[[bodies.refine]]\nmin = [-0.15, 0.0]\nmax = [0.15, 0.008]\n"""
        self.assertEqual(cv.span_sets(scene, 0.5, ["top", "bottom"]), [
            "bodies.top.refine.0.min=[-0.5,0.00952]", "bodies.top.refine.0.max=[0.5,0.01752]",
            "bodies.bottom.refine.0.min=[-0.5,0.0]", "bodies.bottom.refine.0.max=[0.5,0.008]"])
        self.assertEqual(cv.span_sets(scene, 0.5, ["top"])[1], "bodies.top.refine.0.max=[0.5,0.01752]")
        # The scenes refine ANG and HSG plies over the whole beam, with the PVB; FTG-FTG not at all,
        # so the study's C9 has ANG-FTG's case alone.
        self.assertEqual(cv.lg_beam_scenes.whole_beam_bodies("ANG-FTG"), ["top", "pvb"])
        self.assertEqual(cv.lg_beam_scenes.whole_beam_bodies("FTG-HSG"), ["bottom", "pvb"])
        self.assertEqual(cv.lg_beam_scenes.whole_beam_bodies("HSG-ANG"), ["top", "bottom", "pvb"])
        self.assertEqual(cv.lg_beam_scenes.whole_beam_bodies("FTG-FTG"), [])
        c9 = [c for c, end in cv.stage_cases("C9", False, cv.STUDIES["v3"]["seeds"], midpoint=True)]
        self.assertEqual([cv.case_name(c) for c in c9],
                         [f"ANG-FTG-h1000-s0.8-m{k}-midpoint-span500" for k in (1, 2, 3, 4, 5)])
        # C8: FTG-FTG's four meshes, ANG-FTG's seed 2 alone (run with the zone of before).
        c8 = [cv.case_name(c) for c, end in cv.stage_cases("C8", False, cv.STUDIES["v3"]["seeds"], midpoint=True)]
        self.assertEqual(sorted(c8), ["ANG-FTG-h1000-s0.8-m2-midpoint"]
                         + [f"FTG-FTG-h1000-s0.8-m{k}-midpoint" for k in (2, 3, 4, 5)])
        a12 = cv.stage_cases("A12", False, cv.STUDIES["v3"]["seeds"], midpoint=True)
        self.assertEqual([(cv.case_name(c), end) for c, end in a12], [("ANG-FTG-h500-s0.8-m1-midpoint-span500", cv.EARLY)])
        self.assertTrue(all(end == cv.LATE for c, end in cv.stage_cases("C9", False, [1, 2], midpoint=True)))


if __name__ == "__main__":
    unittest.main()
