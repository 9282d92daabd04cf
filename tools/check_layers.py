#!/usr/bin/env python3
"""The house in layers, checked: every project include reaches only its own layer or one below.

    python3 tools/check_layers.py [ROOT]

The layers, bottom to top (README, "Layout"):
    components/     plain tables                     includes: components/
    engine/core/    Model, State, StepInfo, parts,   includes: components/, engine/core/
                    the column list, the step estimate
    systems/        the per-step systems             includes: + systems/
    engine/io/      HDF5, output, checkpoints        includes: + engine/io/ (and the generated gitinfo.h)
    engine/run/     schedule, clock, run loop        includes: + engine/run/
    engine/setup/   scene, mesh, builder, prestress, includes: + engine/setup/
                    static equilibrium, mass scaling
    apps/           the programs                     includes: any of the above, apps/
tests/ and bench/ may include anything. CMake runs this on every build (target `layers`), so a
wrong include fails the build; each layer is also its own library, linked only downward.
Exit 1 with one line per violation (file:line: what it includes and what it may include).
"""
import os
import re
import sys

LAYERS = ["components", "engine/core", "systems", "engine/io", "engine/run", "engine/setup", "apps"]
GENERATED = {"gitinfo.h": "engine/io"}  # generated headers and the lowest layer that may use them
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path):
    for i, name in reversed(list(enumerate(LAYERS))):
        if path == name or path.startswith(name + "/"):
            return i
    return None


def check(root):
    problems = []
    for top in ("components", "engine", "systems", "apps"):
        for folder, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".h", ".cpp")):
                    continue
                rel = os.path.relpath(os.path.join(folder, f), root).replace(os.sep, "/")
                own = layer_of(rel)
                if own is None:
                    problems.append("%s: in no layer (engine/ holds only core/, io/, run/, setup/)" % rel)
                    continue
                with open(os.path.join(root, rel), encoding="utf-8") as src:
                    for n, line in enumerate(src, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        inc = m.group(1)
                        target = layer_of(GENERATED[inc]) if inc in GENERATED else layer_of(inc)
                        if target is None and (inc.startswith(("tests/", "bench/")) or "/" in inc):
                            target = len(LAYERS)  # tests/, bench/ or an unknown folder: above every layer
                        if target is not None and target > own:
                            problems.append("%s:%d: includes \"%s\" (%s), above its layer %s, which may include "
                                            "only %s" % (rel, n, inc, LAYERS[target] if target < len(LAYERS) else
                                                         inc.split("/")[0], LAYERS[own],
                                                         ", ".join(LAYERS[:own + 1])))
    return problems


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = check(root)
    for p in problems:
        print("layers: " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
