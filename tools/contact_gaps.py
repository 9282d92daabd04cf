#!/usr/bin/python3
"""The impactor's gaps in beam results: every stretch after its first contact in which the force
of the probe impactor_total stays below 1 % of its peak (lg-impact's episode test) for at least
0.05 ms, with its start and length and whether the contact came back before the run's end.
It shows what `time.stop.zero_for` would cut: a gap longer than zero_for ends the run, and any
contact after it is not simulated.

    /usr/bin/python3 tools/contact_gaps.py RESULT.h5 [RESULT.h5 ...] [--min MS]"""
import sys

import lg_ensembles as le


def main(argv):
    paths, min_ms = [], le.GAP_MIN_MS
    it = iter(argv)
    for a in it:
        if a in ("-h", "--help"):
            print(__doc__)
            return
        if a == "--min":
            min_ms = float(next(it))
        elif a.startswith("-"):
            sys.exit(f"contact_gaps.py: unexpected option {a!r}\n{__doc__}")
        else:
            paths.append(a)
    if not paths:
        sys.exit(__doc__)
    for p in paths:
        t, force = le.impactor_force(p)
        print(f"{p}: run to {t[-1]:.3f} ms")
        for start, length, is_open in le.contact_gaps(t, force, min_ms):
            print(f"  from {start:.3f} ms, {length:.3f} ms" + (" (the run ended in it)" if is_open else ", then contact again"))


if __name__ == "__main__":
    main(sys.argv[1:])
