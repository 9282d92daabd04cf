#!/usr/bin/python3
"""ANG-FTG past 5 ms (issue 27): the study's runs end at 5 ms, and in every ANG-FTG run the
impactor still presses on the beam there (docs/results/accuracy-cost-v3.md: "at least 4.99 ms (to
the run's end)"), so its contact duration is not known from them. This continues the study's run
of the scenes as they are (stage C9, mesh seed 1: ANG-FTG at a 1 mm fine zone over the whole
beam, results/convergence-v3/ANG-FTG-h1000-s0.8-m1-midpoint-span500) from its 5 ms checkpoint,
with the study's frozen binary and scenes, in a folder of its own, and reports what it does after
5 ms.

    /usr/bin/python3 tools/past_5ms.py run [--end 0.015]   # continues it (checkpoints every 50 us;
                                                          # a stopped run continues where it stopped)
    /usr/bin/python3 tools/past_5ms.py report             # docs/results/contact-past-5ms.md, its
                                                          # figure, and the small files in runs/
"""
import argparse
import json
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import accuracy_page  # noqa: E402  (CUT_SHARE: a contact lasting to the run's end is a lower bound)
import convergence_report  # noqa: E402  (quantities: the study's measures at a time)

ROOT = Path(__file__).resolve().parent.parent
STUDY = ROOT / "results" / "convergence-v3"
SOURCE = "ANG-FTG-h1000-s0.8-m1-midpoint-span500"
MAKEUP = "ANG-FTG"
OUT = ROOT / "results" / "contact-past-5ms"
KEEP = ROOT / "runs" / "contact-past-5ms"
DOC = ROOT / "docs" / "results" / "contact-past-5ms.md"
TIMES = (5e-3, 7.5e-3, 10e-3, 12.5e-3, 15e-3)
ROWS = ("first_break_top_us", "first_break_bottom_us", "broken_length_top_m", "broken_length_bottom_m",
        "fragments_top", "fragments_bottom", "delaminated_mode_I_mm", "delaminated_mode_II_mm", "impulse_Ns")


def case_dir(end):
    return OUT / f"{SOURCE}-to{end * 1e3:g}ms"


def seed_case(d):
    """The source case's result, checkpoint, log and summary folder copied into d, where d has no
    checkpoint yet (the continuation starts from the source's 5 ms checkpoint)."""
    if (d / f"{MAKEUP}.checkpoint.h5").exists():
        return
    src = STUDY / SOURCE
    if not (src / f"{MAKEUP}.checkpoint.h5").exists():
        sys.exit(f"past_5ms: {src / (MAKEUP + '.checkpoint.h5')} is missing: run the study's stage C9 "
                 "(tools/convergence.py run --study v3 --stage C9) first")
    d.mkdir(parents=True, exist_ok=True)
    for name in (f"{MAKEUP}.h5", f"{MAKEUP}.xdmf", f"{MAKEUP}.log"):
        shutil.copy2(src / name, d / name)
    shutil.copytree(src / MAKEUP, d / MAKEUP, dirs_exist_ok=True)
    shutil.copy2(src / f"{MAKEUP}.checkpoint.h5", d / f"{MAKEUP}.checkpoint.h5")  # last: it marks the copy done


def run(end):
    d = case_dir(end)
    seed_case(d)
    frozen = STUDY / "frozen-midpoint"
    cmd = [str(frozen / "lg-impact"), MAKEUP, "--resume", "--end-time", repr(end), "--threads", "1",
           "--out-dir", str(d), "--no-pictures", "--quiet", "--checkpoint-every", "5e-5",
           "--scenes", str(frozen / "scenes")]
    t0 = time.time()
    with open(d / "lg-impact.out", "a") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        for sig in (signal.SIGINT, signal.SIGTERM):  # the run checkpoints and stops (rc 130)
            signal.signal(sig, lambda s, _: p.send_signal(s))
        rc = p.wait()
    # Each segment's wall seconds (a stopped run continues in another): the page's cost.
    times = d / "times.json"
    rows = json.loads(times.read_text()) if times.exists() else []
    rows.append(dict(end=end, wall_seconds=time.time() - t0, rc=rc, finished=time.strftime("%Y-%m-%dT%H:%M:%S")))
    times.write_text(json.dumps(rows, indent=1) + "\n")
    return rc


def contact_end(t, f, end):
    """(last time the force is nonzero, whether that is within CUT_SHARE of the run's end, so a
    lower bound). t and f: the force history; end: the run's end time."""
    nz = np.nonzero(np.abs(f) > 0)[0]
    last = float(t[nz[-1]]) if len(nz) else 0.0
    return last, end - last <= accuracy_page.CUT_SHARE * end


def episodes(t, f):
    """The contact episodes [(first, last sample with force)] of a force history: its runs of
    nonzero force."""
    on = np.nonzero(np.abs(f) > 0)[0]
    if not len(on):
        return []
    cut = np.nonzero(np.diff(on) > 1)[0]
    firsts, lasts = np.r_[on[0], on[cut + 1]], np.r_[on[cut], on[-1]]
    return [(float(t[a]), float(t[b])) for a, b in zip(firsts, lasts)]


def impactor_force(h5):
    """(time, |force|) of the impactor's whole contact (the probe `impactor_total`, as lg-impact's
    contact duration takes it; `impact` where the result lacks it), from the result's series: so
    a run still going (read with HDF5_USE_FILE_LOCKING=FALSE) gives what it has reached."""
    import h5py
    with h5py.File(h5, "r") as f:
        p = "impactor_total" if "series/probes/impactor_total" in f else "impact"
        t = f["series/time"][:]
        fx, fy = f[f"series/probes/{p}/force_x"][:], f[f"series/probes/{p}/force_y"][:]
    n = min(len(t), len(fx), len(fy))
    return t[:n], np.hypot(fx[:n], fy[:n])


def steps_reached(d, summ):
    """The steps the run has taken: its summary's where it has finished, else its log's last
    checkpoint line."""
    log = (d / f"{MAKEUP}.log").read_text(errors="replace")
    hits = re.findall(r"checkpoint at step (\d+) \(t = ([0-9.eE+-]+) s\)", log)
    s = json.loads(summ.read_text())
    if hits and float(hits[-1][1]) > s["end_time"] + 1e-9:
        return int(hits[-1][0])
    return s["run"]["steps"]


def report(end):
    d = case_dir(end)
    summ = d / MAKEUP / "summary.json"
    if not summ.exists():
        sys.exit(f"past_5ms: {summ} is missing: run `tools/past_5ms.py run` first")
    t, f = impactor_force(d / f"{MAKEUP}.h5")
    reached = float(t[-1])
    last, cut = contact_end(t, f, reached)
    eps = episodes(t, f)
    t0 = eps[0][0] if eps else 0.0
    late = [e for e in eps if e[1] > 5e-3]
    # A time counts as reached within a sample of the force history (its series, 0.25 us).
    q = {when: convergence_report.quantities(d / f"{MAKEUP}.h5", summ, when) for when in TIMES if when <= reached + 1e-6}
    src = STUDY / SOURCE / MAKEUP / "summary.json"
    source = json.loads(src.read_text())["run"]["steps"] if src.exists() else None
    times = json.loads((d / "times.json").read_text()) if (d / "times.json").exists() else []
    steps = steps_reached(d, summ)
    cost = (steps - source if source is not None else None, sum(r["wall_seconds"] for r in times))
    KEEP.mkdir(parents=True, exist_ok=True)
    (KEEP / "quantities.json").write_text(json.dumps({f"{k * 1e3:g}": v for k, v in q.items()}, indent=1) + "\n")
    (KEEP / "contact.json").write_text(json.dumps(dict(reached=reached, last_force=last, cut=bool(cut), first=t0,
                                                       episodes=eps), indent=1) + "\n")
    for name in (f"{MAKEUP}.log", "times.json", "lg-impact.out"):
        if (d / name).exists():
            shutil.copy2(d / name, KEEP / name)
    figure(t, f, DOC.with_suffix(".png"))
    partial = reached < end - 1e-6  # a run still going: its last force may not be the last
    lines = page(reached, last, cut, t0, eps, late, q, cost, partial)
    if partial:
        lines[2:2] = [f"*The run has reached {reached * 1e3:.3f} of {end * 1e3:g} ms; `tools/past_5ms.py run` continues "
                      "it from its checkpoint, and this page is written again from what it has then reached.*", ""]
    DOC.write_text("\n".join(lines) + "\n")
    print(f"wrote {DOC.relative_to(ROOT)} (reached {reached * 1e3:.3f} ms)")


def page(reached, last, cut, t0, eps, late, q, cost, partial=False):
    until = (f"at least {(last - t0) * 1e3:.2f} ms after first contact (force still on at the run's end, "
             f"{reached * 1e3:.2f} ms)" if cut else f"{(last - t0) * 1e3:.2f} ms after first contact (the last force at "
             f"{last * 1e3:.3f} ms; none after it to the run's end, {reached * 1e3:.2f} ms)")
    lines = ["# ANG-FTG past 5 ms: how long the impactor stays", "",
             "Generated by `/usr/bin/python3 tools/past_5ms.py report` from the run `tools/past_5ms.py run` makes: the "
             f"study's run of the scenes as they are (`{SOURCE}`, stage C9 of `convergence-v3.md`: ANG-FTG, 1 mm fine "
             "zone over the whole beam, mesh seed 1, safety 0.8) continued from its 5 ms checkpoint with the study's "
             "frozen binary and scenes, on one thread. One mesh and one size: the spread over meshes and the change "
             "with size are not measured past 5 ms.", "",
             f"- Run reached {reached * 1e3:.3f} ms; the continuation took "
             + (f"{cost[0]:,} steps" if cost[0] is not None else "steps not known (the source's summary is gone)")
             + f" in {cost[1]:.0f} s of wall on one thread in its finished segments (`times.json`; a segment still "
             "running is not counted; other runs of ours beside it).",
             f"- Contact until zero for good{' so far, to the time reached' if partial else ''} (the probe "
             f"`impactor_total`: the impactor against every body): {until}.",
             f"- Contact episodes (runs of nonzero impactor force): {len(eps)} in all, {len(late)} of them after 5 ms"
             + (": " + ", ".join(f"{a * 1e3:.3f}-{b * 1e3:.3f} ms" for a, b in late[:8])
                + (" ..." if len(late) > 8 else "") if late else "") + ".",
             "", "The study's quantities at each time (`tools/convergence_report.py`, `quantities`; first breaks in us "
             "after first contact, None where the ply has not broken):", "",
             "| quantity | " + " | ".join(f"{k * 1e3:g} ms" for k in q) + " |",
             "|---|" + "---|" * len(q)]
    for key in ROWS:
        vals = [q[k].get(key) for k in q]
        lines.append(f"| {convergence_report.LABEL.get(key, key)} | "
                     + " | ".join("None" if v is None else f"{v:.4g}" for v in vals) + " |")
    lines += ["", f"![impactor force](contact-past-5ms.png)", "",
              "The small files (the contact figures, the quantities, the run's log and walls) are kept in "
              "`runs/contact-past-5ms/`."]
    return lines


def figure(t, f, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t * 1e3, f * 1e-3, lw=0.6)
    ax.axvline(5.0, color="0.6", ls="--", lw=0.8)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("impactor force, all contacts (kN/m)")
    ax.set_title("ANG-FTG, 1 mm, mesh seed 1: the study's run to 5 ms (left of the line), then continued", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["run", "report"])
    ap.add_argument("--end", type=float, default=0.015, help="end time of the continuation (s)")
    a = ap.parse_args()
    if a.what == "run":
        sys.exit(run(a.end))
    report(a.end)


if __name__ == "__main__":
    main()
