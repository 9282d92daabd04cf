#!/usr/bin/python3
"""Runs the benchmarks (build/shatter_bench) and writes docs/benchmarks.md from their JSON.

    /usr/bin/python3 tools/benchmarks.py [--filter REGEX] [--min-time S] [--bench PATH] [--out FILE]

The page states the machine (CPU model, cores, the load average before and after the run), the
revision, the command, and one table per benchmark family: wall time per iteration, items per
second and the benchmark's counters. The raw JSON goes beside the page (FILE with .json), so a
later run can be compared against it. The benchmarks run one after another, so two rows compare
only as well as the machine's load held still between them; ratios that matter are measured
within one benchmark (lanes, threads) or with random interleaving (docs/performance-history.md).
"""
import argparse
import json
import os
import platform
import subprocess
import sys
from collections import OrderedDict

DEFAULT_FILTER = "-BM_PlateScaling/triangles:1000000|BM_StaticSolve"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def revision(root):
    try:
        rev = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                             check=True).stdout.strip()
        # The page and its JSON are what this run writes: their own changes do not count.
        dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no", "--", ".",
                                ":!docs/benchmarks.md", ":!docs/benchmarks.json"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def si(v):
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if abs(v) >= scale:
            return f"{v / scale:.4g} {unit}"
    return f"{v:.4g}"


def fmt_time(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.4g} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.4g} us"
    return f"{ns:.4g} ns"


def family(name):
    return name.split("/", 1)[0]


STANDARD = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
            "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "items_per_second",
            "bytes_per_second", "label", "aggregate_name", "aggregate_unit", "error_occurred", "error_message"}
TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def tables(benchmarks):
    groups = OrderedDict()
    for b in benchmarks:
        if b.get("run_type") == "aggregate":
            continue
        groups.setdefault(family(b["name"]), []).append(b)
    out = []
    for fam, rows in groups.items():
        counters = sorted({k for b in rows for k in b if k not in STANDARD})
        out.append(f"### {fam}\n")
        out.append("| " + " | ".join(["case", "time per iteration", "items/s"] + counters) + " |")
        out.append("|" + "---|" * (3 + len(counters)))
        for b in rows:
            case = b["name"][len(fam) + 1:] or "-"
            if b.get("error_occurred"):
                out.append("| " + " | ".join([case, "error: " + b.get("error_message", ""), ""] + [""] * len(counters)) + " |")
                continue
            t = b["real_time"] * TO_NS[b.get("time_unit", "ns")]
            ips = si(b["items_per_second"]) if "items_per_second" in b else ""
            cells = [si(b[k]) if isinstance(b.get(k), (int, float)) else "" for k in counters]
            out.append("| " + " | ".join([case, fmt_time(t), ips] + cells) + " |")
        out.append("")
    return "\n".join(out)


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", default=os.path.join(root, "build", "shatter_bench"))
    ap.add_argument("--filter", default=DEFAULT_FILTER)
    ap.add_argument("--min-time", default="0.3")
    ap.add_argument("--out", default=os.path.join(root, "docs", "benchmarks.md"))
    a = ap.parse_args()
    if not os.path.exists(a.bench):
        sys.exit(f"{a.bench}: not found (build the project first: cmake --build build)")
    json_path = os.path.splitext(a.out)[0] + ".json"
    load_before = os.getloadavg()
    cmd = [a.bench, f"--benchmark_filter={a.filter}", f"--benchmark_min_time={a.min_time}",
           f"--benchmark_out={json_path}", "--benchmark_out_format=json"]
    print("running:", " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL)
    if r.returncode != 0:
        sys.exit(f"shatter_bench exited with {r.returncode}")
    load_after = os.getloadavg()
    with open(json_path) as f:
        data = json.load(f)
    ctx = data.get("context", {})
    shown = " ".join(c if " " not in c and "|" not in c else f"'{c}'" for c in
                     ["./build/shatter_bench", f"--benchmark_filter={a.filter}", f"--benchmark_min_time={a.min_time}"])
    page = [
        "# Benchmarks",
        "",
        "Generated by `/usr/bin/python3 tools/benchmarks.py` (do not edit by hand; rerun it). The raw",
        f"JSON is `{os.path.relpath(json_path, os.path.dirname(a.out))}` beside this page.",
        "",
        f"- run: {ctx.get('date', 'unknown')}, revision {revision(root)}, build {ctx.get('library_build_type', '?')} "
        "benchmark library",
        f"- machine: {cpu_model()}, {ctx.get('num_cpus', os.cpu_count())} cores at "
        f"{ctx.get('mhz_per_cpu', '?')} MHz; load average {load_before[0]:.2f} before the run (the 1-minute mean: "
        f"other work on the machine) and {load_after[0]:.2f} after it (the run's own load included)",
        f"- command: `{shown}`",
        "",
        "The benchmarks run one after another: two rows compare only as well as the load held still",
        "between them. Ratios measured within one benchmark (lane widths, threads) or with random",
        "interleaving are in docs/performance-history.md.",
        "",
        tables(data.get("benchmarks", [])),
    ]
    with open(a.out, "w") as f:
        f.write("\n".join(page))
    print(f"wrote {a.out} and {json_path}")


if __name__ == "__main__":
    main()
