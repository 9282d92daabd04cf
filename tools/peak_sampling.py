#!/usr/bin/python3
"""The raw peak force against the output's sampling (the v10 ensembles' raw peak, README "The
ensembles v10"). A result's series holds every k-th step from t = 0 (output.series_every as a
whole number of steps), so its largest impactor force is the largest of those samples, not of
every step. This reads a run made with a sample every step (output.series_every below the step)
and gives: the largest force over every step; the largest over the samples a result with
series_every = 2.5e-7 keeps (every k-th step from t = 0); and the range of the largest over the
k phases such a sampling could have. With a member's own result it first checks that the
every-step run is that member: the same times and forces at the member's samples.

    shatter run SCENE [the member's --set ...] --set output.series_every=1e-9 --end-time 2.5e-5 \\
        --threads 1 -o EVERY.h5
    /usr/bin/python3 tools/peak_sampling.py EVERY.h5 [MEMBER.h5] [--probe impactor_total] [--every 2.5e-7]
"""
import argparse
import sys

import numpy as np


def magnitude(f, probe):
    """The probe's force magnitude (kN/m) and the series' times (s)."""
    g = f["series/probes/" + probe]
    return f["series/time"][:], np.hypot(g["force_x"][:], g["force_y"][:]) * 1e-3


def steps_per_sample(t, every):
    """k: the steps between two samples of a series kept every `every` seconds (at least one)."""
    return max(1, int(round(every / (t[1] - t[0]))))


def phase_maxima(force, k):
    """The largest force a sampling every k steps keeps, for each of its k phases."""
    return np.array([force[p::k].max() for p in range(k)])


def member_matches(t, force, tm, fm):
    """True where the member's samples (tm, fm) up to the every-step run's end are that run's
    values at the same times, bit for bit."""
    m = tm <= t[-1]
    i = np.searchsorted(t, tm[m])
    return bool(np.all(i < len(t)) and np.array_equal(t[i], tm[m]) and np.array_equal(force[i], fm[m]))


def main(argv):
    import h5py
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("every_step")
    ap.add_argument("member", nargs="?")
    ap.add_argument("--probe", default="impactor_total")
    ap.add_argument("--every", type=float, default=2.5e-7, help="the kept series' interval (s)")
    a = ap.parse_args(argv)
    with h5py.File(a.every_step, "r") as f:
        t, force = magnitude(f, a.probe)
    k = steps_per_sample(t, a.every)
    i = int(np.argmax(force))
    phases = phase_maxima(force, k)
    kept = force[0::k]
    print(f"{a.every_step}: step {t[1] - t[0]:.5g} s, a sample every {k} steps")
    print(f"  largest over every step: {force[i]:.1f} kN/m at {t[i] * 1e3:.5f} ms")
    print(f"  largest over the samples kept (one every {k} steps from t = 0): {kept.max():.1f} kN/m "
          f"at {t[int(np.argmax(kept)) * k] * 1e3:.5f} ms")
    print(f"  largest over each of the {k} phases: {phases.min():.1f}-{phases.max():.1f} kN/m "
          f"(median {np.median(phases):.1f})")
    if a.member:
        with h5py.File(a.member, "r") as f:
            tm, fm = magnitude(f, a.probe)
        same = member_matches(t, force, tm, fm)
        print(f"  {a.member}: its samples {'are' if same else 'are NOT'} this run's at the same times; "
              f"its raw peak {fm.max():.1f} kN/m")
        return 0 if same else 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
