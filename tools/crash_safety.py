#!/usr/bin/python3
"""Crash safety, measured: kill -9 a beam run at random moments and check what it leaves.

The run: ANG-FTG of scenes/lg-beam at 4 mm everywhere to 1 ms on 2 threads, a frame every
20 us and a checkpoint every 50 us (so that flushes and checkpoint writes are frequent). It
is killed with SIGKILL at N moments: most drawn uniformly over the run's wall time (seeded,
so the moments are the same on a rerun), some the instant a checkpoint is being written
(its temporary file exists: the result is being flushed and the checkpoint written). After
each kill:
  - the result file opens; every /series dataset has the same length, /series/time rises,
    and the series hold at least the samples of the last checkpoint on disk (they were
    flushed before it was written);
  - every frame group holds every field at its full shape;
  - the checkpoint (if any was written yet) opens whole and is one of the run's
    checkpoints: its step is a multiple of the checkpoint stride;
  - `shatter run --resume CP` continues it to the end, and the result equals the
    uninterrupted run's, dataset by dataset (series, events, frames), bit for bit.
Writes docs/results/crash-safety.md (the table of kills and what each found).

    /usr/bin/python3 tools/crash_safety.py [--kills 20] [--at-checkpoint 6] [--seed 1]
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHATTER = os.path.join(ROOT, "build", "shatter")
SCENE = os.path.join(ROOT, "scenes", "lg-beam", "ANG-FTG.toml")
SETS = ["bodies.%s.refine.0.size=0.004" % b for b in ("top", "pvb", "bottom", "impactor")] + \
       ["bodies.%s.mesh_size=0.004" % b for b in ("top", "pvb", "bottom")] + ["output.frames_every=2e-5"]
END, CP_EVERY = 1e-3, 5e-5


def command(out):
    cmd = [SHATTER, "run", SCENE, "-o", out, "--end-time", str(END), "--checkpoint-every", str(CP_EVERY),
           "--threads", "2", "--quiet"]
    for s in SETS:
        cmd += ["--set", s]
    return cmd


def datasets(f):
    names = []
    f.visititems(lambda n, o: names.append("/" + n) if isinstance(o, h5py.Dataset) else None)
    return sorted(names)


def check_result(path, cp_samples):
    """What the killed run's result holds: (samples, frames, problems)."""
    problems = []
    with h5py.File(path, "r") as f:
        series = [d for d in datasets(f) if d.startswith("/series/")]
        lengths = {f[d].shape[0] for d in series}
        if len(lengths) != 1:
            problems.append("series of unequal length %s" % sorted(lengths))
        t = f["/series/time"][:]
        if len(t) > 1 and not np.all(np.diff(t) > 0):
            problems.append("/series/time does not rise")
        if cp_samples is not None and len(t) < cp_samples:
            problems.append("%d samples, fewer than the checkpoint's %d" % (len(t), cp_samples))
        n_nodes, n_tri = f["/mesh/nodes"].shape[0], f["/mesh/triangles"].shape[0]
        frames = sorted(f["/frames"].keys())
        for g in frames:
            for field, rows in (("nodes/position", n_nodes), ("triangles/max_principal_stress", n_tri)):
                d = f["/frames/%s/%s" % (g, field)]
                if d.shape[0] != rows:
                    problems.append("frame %s %s has %d rows of %d" % (g, field, d.shape[0], rows))
                d[...]  # readable whole
    return len(t), len(frames), problems


def check_checkpoint(path, stride):
    """(step, samples, problems) of the checkpoint on disk, or None if none was written."""
    if not os.path.exists(path):
        return None
    problems = []
    with h5py.File(path, "r") as f:
        for d in datasets(f):
            f[d][...]
        step = int(f["/state/step"][()])
        samples = int(f["/state"].attrs["series_samples"])
    if step % stride != 0:
        problems.append("step %d is no multiple of the checkpoint stride %d" % (step, stride))
    return step, samples, problems


def same_results(a, b):
    differ = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        na, nb = datasets(fa), datasets(fb)
        if na != nb:
            return ["dataset lists differ"]
        for d in na:
            if d.startswith("/meta"):
                continue
            if fa[d].shape != fb[d].shape or fa[d][...].tobytes() != fb[d][...].tobytes():
                differ.append(d)
    return differ


def kill_at(out, delay=None, at_checkpoint=False):
    """Start the run, kill -9 it after `delay` s of stepping or while it writes a checkpoint."""
    for p in (out, out.replace(".h5", ".checkpoint.h5")):
        if os.path.exists(p):
            os.remove(p)
    proc = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    tmp = out.replace(".h5", ".checkpoint.h5") + ".tmp"
    while not os.path.exists(out) and proc.poll() is None:
        time.sleep(0.01)
    start = time.monotonic()
    if at_checkpoint:
        seen = 0
        while proc.poll() is None:
            if os.path.exists(tmp):
                seen += 1
                if seen >= at_checkpoint:
                    break
                while os.path.exists(tmp) and proc.poll() is None:
                    time.sleep(0.0005)
            time.sleep(0.0005)
    else:
        time.sleep(delay)
    finished = proc.poll() is not None
    if not finished:
        proc.send_signal(signal.SIGKILL)
    proc.wait()
    return time.monotonic() - start, finished


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--at-checkpoint", type=int, default=6, help="of the kills, those made during a checkpoint write")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="/tmp/shatter-crash-safety")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "results", "crash-safety.md"))
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    whole = os.path.join(args.work, "whole.h5")
    t0 = time.monotonic()
    subprocess.run(command(whole), check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    with h5py.File(whole, "r") as f:
        dt = float(f["/meta"].attrs["dt"])
    stride = max(1, round(CP_EVERY / dt))
    rng = random.Random(args.seed)
    plan = [("random", rng.uniform(0.3, 0.95 * wall)) for _ in range(args.kills - args.at_checkpoint)]
    plan += [("checkpoint", rng.randint(1, 12)) for _ in range(args.at_checkpoint)]
    rows, failures = [], 0
    for i, (kind, arg) in enumerate(plan):
        out = os.path.join(args.work, "killed.h5")
        cp = out.replace(".h5", ".checkpoint.h5")
        at, finished = kill_at(out, delay=arg if kind == "random" else None,
                               at_checkpoint=arg if kind == "checkpoint" else False)
        problems = []
        c = None
        try:
            c = check_checkpoint(cp, stride)
        except Exception as e:  # noqa: BLE001 - any failure to read is a finding
            problems.append("checkpoint unreadable: %s" % e)
        if c:
            problems += c[2]
        try:
            samples, frames, p = check_result(out, c[1] if c else None)
            problems += p
        except Exception as e:  # noqa: BLE001
            samples, frames = -1, -1
            problems.append("result unreadable: %s" % e)
        resumed = "no checkpoint yet"
        if c and not problems:
            r = subprocess.run([SHATTER, "run", "--resume", cp, "--quiet"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                problems.append("resume failed: %s" % r.stderr.strip().splitlines()[-1:])
            else:
                differ = same_results(whole, out)
                resumed = "identical" if not differ else "differs: " + ", ".join(differ[:3])
                if differ:
                    problems.append(resumed)
        failures += bool(problems)
        what = "at %.2f s" % at if kind == "random" else "during checkpoint write %d (%.2f s)" % (arg, at)
        rows.append((i + 1, what + (" (had finished)" if finished else ""), samples, frames,
                     "step %d" % c[0] if c else "none", resumed, "; ".join(problems) or "ok"))
        print("kill %2d %-36s samples %5d frames %3d checkpoint %-10s resumed: %s; %s" % rows[-1], flush=True)
    write_doc(args, rows, wall, stride, failures)
    return 1 if failures else 0


def write_doc(args, rows, wall, stride, failures):
    os.makedirs(os.path.dirname(args.doc), exist_ok=True)
    with open(args.doc, "w") as f:
        f.write("# Crash safety: kill -9 at %d moments of a beam run\n\n" % len(rows))
        f.write("Generated by `/usr/bin/python3 tools/crash_safety.py --kills %d --at-checkpoint %d --seed %d` "
                "(see its header for what is checked). The run: ANG-FTG at 4 mm to 1 ms on 2 threads, a frame "
                "every 20 us, a checkpoint every 50 us (every %d steps); uninterrupted it took %.1f s of wall "
                "time here.\n\n" % (len(rows), args.at_checkpoint, args.seed, stride, wall))
        f.write("Kills with a problem: **%d of %d**.\n\n" % (failures, len(rows)))
        f.write("| kill | when | samples on disk | frames on disk | checkpoint on disk | resumed to the end | found |\n")
        f.write("|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %d | %s | %d | %d | %s | %s | %s |\n" % r)


if __name__ == "__main__":
    sys.exit(main())
