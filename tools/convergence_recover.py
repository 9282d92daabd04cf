"""A study's kept files recovered from its committed report, for cases whose runs are gone
(tools/convergence.py recover): each case's quantities from the per-run table
(docs/results/<doc>.csv, one row per case and stage, written by convergence_report.write), its
walls and the 2-thread timings from the report's cost tables (<doc>.md, "What accuracy costs").

The table holds every quantity as convergence_report.quantities gave it (Python's repr of a
float reads back to the same float), so a case's quantities.json is its own, with its reached
end (0.3 ms, or 5 ms where the table has its late row). Its wall seconds are the table's
(rounded to 0.1 s); where a case has both stages the table gives only their sum, and the
0.3 ms part is read from the early cost table (1 thread, the study's) where the case has a row
there, else left unknown (0: the tables print "-"). The timings on 2 threads alone are read
from the same tables' second column where it gives a measured figure (not a "~" estimate).
The frozen copies' revisions come from the report's text (their binaries and scenes are built
and written from those revisions when a stage runs: tools/convergence.py freeze). Every
recovered file says so ("recovered": the table it came from)."""
import csv
import json
import re
from pathlib import Path

import convergence_report

LATE_ONLY = ("contact_ms", "full_peak_kN")  # quantities() gives these only past 1 ms
TEXT = re.compile(r"^crossings_.*_mm$")      # the crossings' x as a space-separated string


def value(key, text):
    """A quantity as quantities() gave it, from its text in the table."""
    if TEXT.match(key):
        return text
    if text == "":
        return None
    if re.fullmatch(r"-?\d+", text):
        return int(text)
    return float(text)


def table_rows(csv_path):
    """{case: {"early": q, "late": q or None, "wall_s": s}} from the per-run table."""
    out = {}
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            c = out.setdefault(r["case"], {"early": None, "late": None, "wall_s": float(r["wall_s"])})
            q = {k: value(k, v) for k, v in r.items() if k not in ("case", "stage", "wall_s")}
            if r["stage"] == "early":
                q = {k: v for k, v in q.items() if k not in LATE_ONLY}
            c[r["stage"]] = q
    return out


def cost_walls(md_path):
    """[(makeup, viscous or None, fine m, safety, wall 1 thread s, wall 2 threads alone s or None)]
    of the report's cost tables at 0.3 ms."""
    out, head = [], None
    for line in Path(md_path).read_text().splitlines():
        m = re.match(r"^### (\S+?)( with the midpoint form)?, at 0\.3 ms$", line)
        if m:
            head = (m.group(1), "midpoint" if m.group(2) else None)
            continue
        if line.startswith("#"):
            head = None
        m = re.match(r"^\| ([0-9.]+) mm, ([0-9.]+) \| ([0-9]+) \| ([0-9]+|-|~[0-9]+) \|", line)
        if head and m:
            alone = float(m.group(4)) if m.group(4).isdigit() else None
            out.append((*head, float(m.group(1)) * 1e-3, float(m.group(2)), float(m.group(3)), alone))
    return out


def recover(store, doc, name, all_cases, case_name, early, late):
    """Writes store/<case>/ (summary.json, times.json, quantities.json) for every case of the
    table that the store lacks, and store/timing.json where it lacks one; returns the cases."""
    rows = table_rows(doc / f"{name}.csv")
    walls = cost_walls(doc / f"{name}.md")
    made = []
    for c in all_cases:
        r = rows.get(case_name(c))
        d = store / case_name(c)
        if r is None or (d / "quantities.json").exists():
            continue
        end = late if r["late"] else early
        key = (c["makeup"], c.get("viscous"), c["fine"], c["safety"])
        in_cost_tables = c["seed"] == all_cases[0]["seed"] and not (c.get("bound") or c.get("mu") or c.get("share"))
        early_wall = next((w[4] for w in walls if w[:4] == key), None) if in_cost_tables else None
        # Where the cost table gives its 0.3 ms part, the rest is the later segment: to 5 ms where it
        # reached it, else an attempt towards it that stopped (as log_time records one).
        times = ([dict(end=early, wall_seconds=early_wall, rc=0),
                  dict(end=late, wall_seconds=round(r["wall_s"] - early_wall, 1), rc=0 if r["late"] else 130)]
                 if early_wall is not None and r["wall_s"] > early_wall else [dict(end=end, wall_seconds=r["wall_s"], rc=0)])
        (d / c["makeup"]).mkdir(parents=True, exist_ok=True)
        tag = f"docs/results/{name}.csv and .md"
        (d / c["makeup"] / "summary.json").write_text(json.dumps(dict(end_time=end, recovered=tag)) + "\n")
        (d / "times.json").write_text(json.dumps([dict(t, threads=1, recovered=tag) for t in times], indent=1) + "\n")
        (d / "quantities.json").write_text(json.dumps(dict(end=end, version=convergence_report.QUANTITIES_VERSION,
                                                           early=r["early"], late=r["late"], recovered=tag)) + "\n")
        made.append(case_name(c))
    page = (doc / f"{name}.md").read_text()
    for frozen, pattern in (("frozen", r"frozen at revision ([0-9a-f]+)"), ("frozen-midpoint", r"`frozen-midpoint`, revision ([0-9a-f]+)")):
        m = re.search(pattern, page)
        if m and not (store / frozen / "revision.txt").exists():
            (store / frozen).mkdir(parents=True, exist_ok=True)
            (store / frozen / "revision.txt").write_text(m.group(1) + "\n")
    if not (store / "timing.json").exists():
        timing = [dict(makeup=w[0], fine=w[2], safety=w[3], viscous=w[1], wall_seconds=w[5], rc=0)
                  for w in walls if w[5] is not None]
        store.mkdir(parents=True, exist_ok=True)
        (store / "timing.json").write_text(json.dumps(dict(rows=timing, recovered=f"docs/results/{name}.md"), indent=1) + "\n")
    return made

