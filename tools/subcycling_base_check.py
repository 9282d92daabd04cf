#!/usr/bin/python3
# Usage: /usr/bin/python3 tools/subcycling_base_check.py MAKEUP (ANG-FTG or FTG-FTG), from the repository root.
# The base case (midpoint, 1 mm, mesh 1) to 0.3 ms with frozen-subcycling's binary and no subcycling,
# its quantities against the kept base's: the new binary's default path gives the study's base.
import json, subprocess, sys
from pathlib import Path
sys.path.insert(0, "tools")
import convergence as cv, convergence_report as cr
out = Path("results/convergence-v3")
mk = sys.argv[1]
every = cv.cases(False, [1, 2, 3, 4, 5], ["mesh_jitter=delaunay"], True)
c = next(c for c in every if cv.case_name(c) == f"{mk}-h1000-s0.8-m1-midpoint-sub3")
d = Path(f"/tmp/subcycling-base-{mk}")
cmd = cv.command(out, c, cv.EARLY, d=d, checkpoints=False)
cmd = [a for a in cmd if a != "time.subcycling=3"]
print(" ".join(cmd))
subprocess.run(cmd, check=True)
q = cr.quantities(d / f"{mk}.h5", d / mk / "summary.json", cv.EARLY)
old = json.loads((out / f"{mk}-h1000-s0.8-m1-midpoint" / "quantities.json").read_text())["early"]
diff = {k: (q.get(k), old.get(k)) for k in sorted(set(q) | set(old)) if q.get(k) != old.get(k)}
print("equal" if not diff else f"differs: {diff}")
