"""tools/run_store.py keeps a run's small files and nothing else, and copies them back without
overwriting; tools/convergence_report.py reports from kept cases alone, will not write a page
from fewer runs than it reports, and keeps the sections whose runs are gone;
tools/convergence_recover.py gives a study's cases back from its committed report."""
import contextlib
import io
import json
import os
import tempfile
import unittest
from pathlib import Path

import convergence_report
import run_store


def touch(path, text="x", executable=False):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    if executable:
        os.chmod(path, 0o755)


class Store(unittest.TestCase):
    def test_only_the_small_files_of_finished_members_and_cases(self):
        with tempfile.TemporaryDirectory() as t:
            src = os.path.join(t, "src")
            e = os.path.join(src, "FTG-ANG-ensemble")
            for n in ("member-0001.status", "member-0001.summary", "member-0001.beam", "member-0001.page.json",
                      "member-0001.log", "member-0001.h5", "member-0001.checkpoint.h5", "member-0001.xdmf",
                      "member-0002.log", "member-0002.out", "member-0002.checkpoint.h5", "ensemble.txt", "beam.csv",
                      "beam.png", "summary.csv.tmp"):
                touch(os.path.join(e, n))
            c = os.path.join(src, "ANG-FTG-h500-s0.8-m1")
            for n in ("times.json", "quantities.json", "ANG-FTG/summary.json", "ANG-FTG.h5", "ANG-FTG.log"):
                touch(os.path.join(c, n))
            touch(os.path.join(src, "frozen", "lg-impact"), executable=True)
            touch(os.path.join(src, "frozen", "revision.txt"), "8c789cd\n")
            touch(os.path.join(src, "frozen", "scenes", "ANG-FTG.toml"))
            self.assertEqual(run_store.kept_files(src), sorted([
                "FTG-ANG-ensemble/beam.csv", "FTG-ANG-ensemble/ensemble.txt", "FTG-ANG-ensemble/member-0001.beam",
                "FTG-ANG-ensemble/member-0001.log", "FTG-ANG-ensemble/member-0001.page.json",
                "FTG-ANG-ensemble/member-0001.status", "FTG-ANG-ensemble/member-0001.summary",
                "ANG-FTG-h500-s0.8-m1/ANG-FTG.log", "ANG-FTG-h500-s0.8-m1/ANG-FTG/summary.json",
                "ANG-FTG-h500-s0.8-m1/quantities.json", "ANG-FTG-h500-s0.8-m1/times.json",
                "frozen/revision.txt", "frozen/scenes/ANG-FTG.toml"]))
            dst = os.path.join(t, "dst")
            self.assertEqual(run_store.copy(src, dst), 13)
            # Copied back over runs that went on: what is there stays.
            touch(os.path.join(dst, "FTG-ANG-ensemble", "beam.csv"), "kept")
            touch(os.path.join(src, "FTG-ANG-ensemble", "beam.csv"), "newer")
            self.assertEqual(run_store.copy(dst, src, no_clobber=True), 0)
            self.assertEqual(open(os.path.join(src, "FTG-ANG-ensemble", "beam.csv")).read(), "newer")


def kept_case(out, name, end, value):
    """A convergence case kept as its small files: reached `end`, its early quantity `value`."""
    d = out / name
    touch(str(d / "ANG-FTG" / "summary.json"), json.dumps({"end_time": end}))
    touch(str(d / "times.json"), json.dumps([{"end": end, "wall_seconds": 10.0}]))
    touch(str(d / "quantities.json"), json.dumps({"end": end, "version": convergence_report.QUANTITIES_VERSION,
                                                  "early": {"peak_force_kN": value}, "late": None}))


class KeptCases(unittest.TestCase):
    def test_rows_from_kept_cases_and_no_page_from_fewer_runs(self):
        with tempfile.TemporaryDirectory() as t:
            out, doc = Path(t) / "runs", Path(t) / "doc"
            cases = [dict(makeup="ANG-FTG", name=f"case-{k}") for k in (1, 2)]
            for c, v in zip(cases, (350.0, 360.0)):
                kept_case(out, c["name"], 3e-4, v)
            rows = convergence_report.collect(out, cases, lambda c: c["name"], 3e-4, 5e-3)
            self.assertEqual([(r["case"], r["early"]["peak_force_kN"], r["wall_s"]) for r in rows],
                             [("case-1", 350.0, 10.0), ("case-2", 360.0, 10.0)])
            page = doc / "convergence.md"
            touch(str(page), "... 26 of 60 runs have reached 0.3 ms; 1 of 30 planned have reached 5 ms. ...")
            self.assertEqual(convergence_report.runs_reported(page), (26, 1))
            with contextlib.redirect_stdout(io.StringIO()) as said:
                self.assertEqual(convergence_report.write(out, doc, cases, lambda c: c["name"], 3e-4, 5e-3), 1)
            self.assertIn("fewer than the 26 and 1", said.getvalue())
            self.assertEqual(page.read_text(), "... 26 of 60 runs have reached 0.3 ms; 1 of 30 planned have reached 5 ms. ...")


if __name__ == "__main__":
    unittest.main()


class Recover(unittest.TestCase):
    def test_a_cases_quantities_and_walls_come_back_from_the_committed_report(self):
        # Two cases as write() tabulates them (csv.DictWriter of each stage's quantities), the
        # second with a 5 ms row, and a cost table at 0.3 ms giving the second one's early wall
        # (138 s of its 2425.4) and a 2-thread timing (84 s): recovered, collect() gives back
        # every quantity with its type (int, float, None, the crossings' text) and the walls.
        import csv as csvmod
        import convergence_recover
        early = {"dt_s": 3.5e-09, "first_break_top_us": 1.5159733180307273, "fragments_top": 4,
                 "first_break_bottom_us": None, "crossings_top_upper_mm": "-0.5 0.5", "crossings_top_lower_mm": ""}
        late = dict(early, fragments_top=9, contact_ms=4.99, full_peak_kN=None)
        cases = [dict(makeup="ANG-FTG", fine=0.0005, safety=0.8, seed=1, late=None, viscous="midpoint"),
                 dict(makeup="ANG-FTG", fine=0.001, safety=0.8, seed=1, late="B8", viscous="midpoint")]
        def name(c):
            return f"{c['makeup']}-h{round(c['fine'] * 1e6)}-m{c['seed']}"

        with tempfile.TemporaryDirectory() as t:
            doc, store = Path(t) / "doc", Path(t) / "store"
            doc.mkdir()
            flat = [dict(case=name(cases[0]), stage="early", wall_s=616.0, **early),
                    dict(case=name(cases[1]), stage="early", wall_s=2425.4, **early),
                    dict(case=name(cases[1]), stage="late", wall_s=2425.4, **late)]
            with open(doc / "study.csv", "w", newline="") as f:
                w = csvmod.DictWriter(f, fieldnames=list(dict.fromkeys(k for r in flat for k in r)))
                w.writeheader()
                w.writerows(flat)
            (doc / "study.md").write_text(
                "... frozen at revision 8c789cd.\n(`frozen-midpoint`, revision f206144)\n## What accuracy costs\n\n"
                "### ANG-FTG with the midpoint form, at 0.3 ms\n\n| fine zone, safety | wall | alone |\n|---|---|---|\n"
                "| 1 mm, 0.8 | 138 | 84 | top first |\n\n### ANG-FTG with the midpoint form, at 5 ms\n\n"
                "| 1 mm, 0.8 | 2425 | ~1476 | top first |\n")
            made = convergence_recover.recover(store, doc, "study", cases, name, 3e-4, 5e-3)
            self.assertEqual(made, [name(c) for c in cases])
            rows = convergence_report.collect(store, cases, name, 3e-4, 5e-3)
            self.assertEqual([r["early"] for r in rows], [early, early])
            self.assertEqual([type(v) for v in rows[0]["early"].values()], [type(v) for v in early.values()])
            self.assertEqual([r["late"] for r in rows], [None, late])
            self.assertEqual([(r["wall_s"], r["wall_early_s"]) for r in rows], [(616.0, 616.0), (2425.4, 138.0)])
            timing = json.loads((store / "timing.json").read_text())["rows"]
            self.assertEqual([(x["fine"], x["safety"], x["viscous"], x["wall_seconds"]) for x in timing],
                             [(0.001, 0.8, "midpoint", 84.0)])
            self.assertEqual((store / "frozen" / "revision.txt").read_text(), "8c789cd\n")
            self.assertEqual((store / "frozen-midpoint" / "revision.txt").read_text(), "f206144\n")
            # A case the store has is left as it is.
            self.assertEqual(convergence_recover.recover(store, doc, "study", cases, name, 3e-4, 5e-3), [])

    def test_kept_sections_come_back_marked_once(self):
        with tempfile.TemporaryDirectory() as t:
            page = Path(t) / "p.md"
            page.write_text("# T\n\n## A\n\ntext a\n\n## The midpoint series with X\n\ntable x\n\n## B\n\nb\n")
            once = convergence_report.kept_sections(page, "## The midpoint series with ")
            self.assertEqual(once, ["## The midpoint series with X", "", convergence_report.KEPT, "", "table x", ""])
            page.write_text("\n".join(["# T", ""] + once + ["## B", ""]) + "\n")
            self.assertEqual(convergence_report.kept_sections(page, "## The midpoint series with "), once)
