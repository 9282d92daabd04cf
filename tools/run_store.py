#!/usr/bin/python3
"""Long runs kept as their small files, so that a checkout without results/ goes on from them.

    /usr/bin/python3 tools/run_store.py copy SRC DST [--no-clobber]

copies every file under SRC to the same place under DST except results, checkpoints,
ParaView files, pictures, half-written files (*.h5, *.xdmf, *.png, *.tmp) and executables (a
frozen binary: its revision is kept and built again, tools/convergence.py), and of an
ensemble's members only those finished (member-KKKK.* where member-KKKK.status is there: a
member still running starts over where its files are copied back). With --no-clobber a file
already in DST is left as it is (copying a store back into runs that went on since).

What is kept is what the tables and pages read once the results are gone: an ensemble
member's .status, .summary, .beam and .page.json (README, "Ensembles kept as their tables"),
a convergence case's summary.json, times.json and quantities.json (tools/convergence.py), and
the logs. tools/ensembles.sh and tools/convergence.py keep into runs/ (committed) and copy
back from it before they run.
"""
import os
import re
import shutil
import sys

SKIP = (".h5", ".xdmf", ".png", ".tmp")
MEMBER = re.compile(r"^(member-\d{4})\.")


def kept_files(src):
    """The files under src that a store keeps, as paths relative to src, sorted."""
    out = []
    for d, _, names in os.walk(src):
        for n in names:
            if n.endswith(SKIP) or os.access(os.path.join(d, n), os.X_OK):  # results, executables
                continue
            m = MEMBER.match(n)
            if m and not os.path.exists(os.path.join(d, m.group(1) + ".status")):
                continue
            out.append(os.path.relpath(os.path.join(d, n), src))
    return sorted(out)


def copy(src, dst, no_clobber=False):
    """Copies kept_files(src) into dst; returns how many were written."""
    n = 0
    if not os.path.isdir(src):
        return n
    for rel in kept_files(src):
        to = os.path.join(dst, rel)
        if no_clobber and os.path.exists(to):
            continue
        os.makedirs(os.path.dirname(to), exist_ok=True)
        shutil.copy2(os.path.join(src, rel), to)
        n += 1
    return n


def main(argv):
    usage = __doc__.split("\n\n")[1]
    if "-h" in argv or "--help" in argv:
        print(usage)
        return
    args = [a for a in argv if a != "--no-clobber"]
    if len(args) != 3 or args[0] != "copy" or any(a.startswith("-") for a in args):
        sys.exit(f"run_store.py: expected `copy SRC DST [--no-clobber]`, got {' '.join(argv) or 'nothing'}\n{usage}")
    n = copy(args[1], args[2], "--no-clobber" in argv)
    print(f"run_store.py: {n} files from {args[1]} into {args[2]}")


if __name__ == "__main__":
    main(sys.argv[1:])
