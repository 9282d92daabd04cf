"""tools/run_store.py keeps a run's small files and nothing else, and copies them back without
overwriting; tools/convergence_report.py reports from kept cases alone and will not write a
page from fewer runs than it reports."""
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
