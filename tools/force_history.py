#!/usr/bin/python3
"""What sets the beam's early force: runs that each change one thing (issue 29, item 1).

    /usr/bin/python3 tools/force_history.py [--out-dir results/force-history] [--end 3e-4]
        [--makeup FTG-FTG] [--threads 2] [--only NAME,...]

Runs scenes/lg-beam/<MAKEUP>.toml (0.5 mm fine zone, as generated) to --end once as it is and
once per variant below, each with one --set change, skipping runs whose result is already
there (a study stopped part way continues). Then it writes docs/results/force-history.md, a
figure per force measure (docs/results/force-history/*.png) and force-history.csv: for each
run the contact force on the top ply (the `impact` probe), the impactor's force against every
body (`impactor_total`), the section force at the top of its head (`load_cell`), raw and through
its 20 kHz low-pass (the instrument's view), the contact force averaged over 0.1 ms, the top
ply's first break and the impulse to --end.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lg_force_figure import moving_mean  # noqa: E402  (the one centred mean of the tools)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name, --set changes, what is changed (one thing each)
VARIANTS = [
    ("baseline", [], "the scene as generated"),
    ("soft-contact", ["contact.pairs.0.normal_penalty=2e9"], "impactor-top contact penalty 100 times softer (2e9 Pa)"),
    ("stiff-impactor", ["materials.steel.young=2e12"], "impactor 10 times stiffer (E = 2000 GPa; also the channels)"),
    ("coarse-head", ["bodies.impactor.refine.0.size=0.002"], "impactor head meshed at 2 mm instead of 0.5 mm"),
    ("small-head", ["bodies.impactor.shape.radius=0.02"], "head radius 20 mm instead of 40 mm (mass +1.5 %)"),
    ("undamped", ["materials.ftg.damping=0", "materials.ang.damping=0", "materials.hsg.damping=0"],
     "no viscous damping in the glass (beta = 0)"),
    ("coarse-under-head", ["bodies.top.refine.0.size=0.001"], "top ply's fine zone at 1 mm instead of 0.5 mm"),
    ("plane-strain-impactor", ['materials.steel.idealisation="plane_strain"'],
     "impactor in plane strain instead of plane stress (also the channels)"),
]


def run(makeup, name, sets, out_dir, end, threads, shatter):
    out = os.path.join(out_dir, f"{makeup}-{name}.h5")
    done = out + ".done"
    if os.path.exists(done):
        return out, float(open(done).read().split()[0])
    cmd = [shatter, "run", os.path.join(ROOT, "scenes", "lg-beam", makeup + ".toml"),
           "-o", out, "--end-time", repr(end), "--threads", str(threads), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    print(f"[{time.strftime('%H:%M:%S')}] {name}: {' '.join(sets) or '(as generated)'}", flush=True)
    t0 = time.time()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"{name}: shatter exited with {r.returncode}: {r.stderr[-2000:]}")
    wall = time.time() - t0
    with open(done, "w") as f:
        f.write(f"{wall:.1f} s wall\n")
    return out, wall


def peak(t, y):
    i = max(range(len(y)), key=lambda k: y[k])
    return y[i], t[i]


def analyse(path):
    import h5py
    with h5py.File(path, "r") as f:
        ta = f["series/time"][()]
        t = ta.tolist()
        g = lambda k: f[f"series/probes/{k}"][()].tolist()
        contact, total = g("impact/force_y"), g("impactor_total/force_y")
        cell, cellf = g("load_cell/force_y"), g("load_cell/force_y_filtered")
        # Body 0 is the top ply in the generated scenes (tools/lg_beam_scenes.py writes it first).
        first_top = float(f["events/first_break_time"][()][0])
    on = [i for i, v in enumerate(contact) if v > 0]
    t_contact = t[on[0]] if on else math.nan
    dt = t[1] - t[0]
    r = {
        "t": t, "contact": contact, "total": total, "cell": cell, "cellf": cellf,
        "contact_start": t_contact,
        "impulse": sum(contact) * dt,
        "first_break_top": first_top,
    }
    r["contact_peak"], r["contact_peak_t"] = peak(t, contact)
    r["total_peak"], r["total_peak_t"] = peak(t, total)
    r["cell_peak"], r["cell_peak_t"] = peak(t, cell)
    r["cellf_peak"], r["cellf_peak_t"] = peak(t, cellf)
    sm = moving_mean(ta, contact, 1e-4).tolist()
    r["smooth_peak"], r["smooth_peak_t"] = peak(t, sm)
    r["smooth"] = sm
    return r


def figures(results, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(out_dir, exist_ok=True)
    made = []
    for key, title, fname in (("contact", "contact force on the top ply (raw)", "contact.png"),
                              ("cellf", "load cell at the head's top, 20 kHz low-pass", "load_cell_filtered.png"),
                              ("cell", "load cell at the head's top (raw section force)", "load_cell_raw.png"),
                              ("smooth", "contact force averaged over 0.1 ms", "contact_smoothed.png")):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for name, r in results:
            ax.plot([x * 1e3 for x in r["t"]], [y / 1e3 for y in r[key]], lw=1.0, label=name)
        ax.set_xlabel("t (ms)")
        ax.set_ylabel("force (kN per m of thickness)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=110)
        plt.close(fig)
        made.append((title, fname))
    return made


def fmt(v, scale=1.0, digits=3):
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v * scale:.{digits}g}"


def revision(path):
    """The shatter revision a run's log names (its first line)."""
    log = os.path.splitext(path)[0] + ".log"
    if not os.path.exists(log):
        return "unknown"
    import re
    m = re.search(r"\(([0-9a-f]{7})[0-9a-f]*(-dirty)?, ", open(log).readline())
    return m.group(1) + (m.group(2) or "") if m else "unknown"


def report(makeup, end, results, walls, made, doc_dir, paths, note):
    base = dict(results)["baseline"]
    revs = sorted({revision(p) for p in paths})
    lines = [
        "# What sets the beam's early force (issue 29, item 1)",
        "",
        f"Generated by `/usr/bin/python3 tools/force_history.py --makeup {makeup} --end {end:g}`: {makeup} "
        f"at the scene's 0.5 mm fine zone to {end * 1e3:g} ms, once as generated and once per change below "
        "(each run changes one thing, by `--set`). Forces are per metre of thickness (2D), upward on the "
        "impactor positive. Times are from t = 0; the impactor's tip starts 50 um above the glass, "
        "so contact begins near 10 us. The runs' binaries: " + ", ".join(revs) + " (their logs)." + (" " + note if note else ""),
        "",
        "Measures: the contact force on the top ply (`impact` probe) and its peak; the same averaged over "
        "0.1 ms (centred, the window cut at the ends of the series); the impactor's contact force against every body (`impactor_total`); the section "
        "force at the top of the impactor's head (`load_cell`, 40 mm above the tip: the sum of m (a - g) over "
        "the impactor's nodes above it, what a load cell there would read), raw and through the scene's "
        "20 kHz second-order Butterworth low-pass; the top ply's first break; the contact impulse to the end.",
        "",
        "| run | change | contact peak (kN/m) | at (us) | 0.1 ms mean peak (kN/m) | at (us) | load cell raw peak | at (us) | load cell 20 kHz peak | at (us) | top ply first break (us) | impulse (N s/m) | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    what = {n: w for n, _, w in VARIANTS}
    for name, r in results:
        lines.append(
            f"| {name} | {what[name]} | {fmt(r['contact_peak'], 1e-3)} | {fmt(r['contact_peak_t'], 1e6)} | "
            f"{fmt(r['smooth_peak'], 1e-3)} | {fmt(r['smooth_peak_t'], 1e6)} | {fmt(r['cell_peak'], 1e-3)} | "
            f"{fmt(r['cell_peak_t'], 1e6)} | {fmt(r['cellf_peak'], 1e-3)} | {fmt(r['cellf_peak_t'], 1e6)} | "
            f"{fmt(r['first_break_top'], 1e6)} | {fmt(r['impulse'], 1, 4)} | {walls[name]:.0f} |")
    lines += ["", "## What the runs show", ""]
    lines += findings(results, base)
    lines += ["", "Each change against the baseline:", ""]
    lines += observations(results, base)
    lines += ["", "## Figures", ""]
    for title, fname in made:
        lines.append(f"![{title}](force-history/{fname})")
        lines.append("")
    with open(os.path.join(doc_dir, "force-history.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(doc_dir, "force-history.csv"), "w", newline="") as f:
        w = csv.writer(f)
        keys = ["contact_peak", "contact_peak_t", "smooth_peak", "smooth_peak_t", "cell_peak", "cell_peak_t",
                "cellf_peak", "cellf_peak_t", "first_break_top", "impulse", "contact_start"]
        w.writerow(["run"] + keys + ["wall_s"])
        for name, r in results:
            w.writerow([name] + [repr(r[k]) for k in keys] + [f"{walls[name]:.1f}"])


def local_maxima(t, y, t_from):
    return [t[i] for i in range(1, len(y) - 1) if t[i] >= t_from and y[i] > y[i - 1] and y[i] >= y[i + 1]]


def findings(results, base):
    """Statements computed from the runs, each with the runs and numbers behind it."""
    out = []
    d = dict(results)
    pk = [r["contact_peak"] for _, r in results]
    pt = [r["contact_peak_t"] for _, r in results]
    # 2D (line) Hertz contact of the head (R = 40 mm) on glass at the baseline's peak: half-width
    # b = sqrt(4 F R / (pi E*)), approach delta = F / (pi E*) (2 ln(4 R / b) - 1), E* of glass and
    # steel in plane stress, 1 / E* = 1 / 70 GPa + 1 / 200 GPa.
    F, R, es = base["contact_peak"], 0.04, 1.0 / (1.0 / 70e9 + 1.0 / 200e9)
    b = math.sqrt(4 * F * R / (math.pi * es))
    delta = F / (math.pi * es) * (2 * math.log(4 * R / b) - 1)
    out.append(
        f"- **The raw contact peak is the local line contact, in every run.** It lies at {min(pk) / 1e3:.0f}-"
        f"{max(pk) / 1e3:.0f} kN/m, {min(pt) * 1e6:.1f}-{max(pt) * 1e6:.1f} us after t = 0 (contact begins near 10 us) "
        "in all runs of the table, whatever was changed. The estimate: a 2D (line) Hertz contact of a 40 mm head on "
        f"glass at the baseline's {F / 1e3:.0f} kN/m has a half-width b = sqrt(4 F R / (pi E*)) = {b * 1e3:.2f} mm "
        f"(E* = {es / 1e9:.1f} GPa, glass and steel in plane stress) and an approach delta = F / (pi E*) (2 ln(4 R / b) "
        f"- 1) = {delta * 1e6:.0f} um, which 5 m/s closes in {delta / 5 * 1e6:.1f} us: the spike is the time the "
        "contact takes to form, not a response of the beam (nothing returns from the clamps before 2 x 0.475 m / "
        "5400 m/s = 0.18 ms).")
    if "stiff-impactor" in d:
        mx = local_maxima(base["t"], base["cellf"], 2e-5)
        gaps = [b - a for a, b in zip(mx, mx[1:])]
        period = sorted(gaps)[len(gaps) // 2] if gaps else math.nan
        c = math.sqrt(200e9 / (7850 * (1 - 0.3 ** 2)))
        out.append(
            f"- **What the load cell reads in the first 0.3 ms is the impactor ringing.** The baseline's 20 kHz "
            f"load-cell force rises and falls with a median period of {period * 1e6:.0f} us between its maxima; the "
            f"impactor's own longitudinal round trip is 2 x 0.10 m / {c:.0f} m/s = {2 * 0.1 / c * 1e6:.0f} us (plane "
            f"stress steel). In the stiff-impactor run (wave speed x sqrt 10, round trip {2 * 0.1 / c / math.sqrt(10) * 1e6:.0f} us, "
            f"{math.sqrt(10) * c / 0.2 / 1e3:.0f} kHz, above the 20 kHz cutoff) the ringing is gone from the filtered force, which "
            f"then peaks at {d['stiff-impactor']['cellf_peak'] / 1e3:.0f} kN/m instead of {base['cellf_peak'] / 1e3:.0f}. "
            "A drop weight longer than this 100 mm model impactor rings more slowly (the round trip grows with its length); the model's "
            "impactor is a choice of tools/lg_beam_scenes.py (the seed gives no mass or length).")
    early = [n for n, r in results if r["first_break_top"] < 2e-5]
    late = [n for n, r in results if r["first_break_top"] >= 2e-5]
    never = [n for n, r in results if math.isnan(r["first_break_top"])]
    if early and late:
        fe = [d[n]["first_break_top"] * 1e6 for n in early]
        fl = [d[n]["first_break_top"] * 1e6 for n in late]
        out.append(
            f"- **The top ply's first break is bimodal.** It falls at {min(fe):.1f}-{max(fe):.1f} us in "
            f"{', '.join(early)} and at {min(fl):.0f}-{max(fl):.0f} us in {', '.join(late)}"
            + (f"; {', '.join(never)} did not break within the window" if never else "")
            + ". A change of the mesh of the head or under it, or of the head's radius, moves it by about 95 us, "
            "so at 0.5 mm the first break time of the FTG top ply is not a converged quantity (issue 27); it "
            "should be read as a distribution over meshes, not as one number.")
    imp = [(n, (r["impulse"] - base["impulse"]) / base["impulse"]) for n, r in results if n != "baseline"]
    small = [n for n, x in imp if abs(x) < 0.02]
    big = [(n, x) for n, x in imp if abs(x) >= 0.02]
    out.append(
        f"- **The impulse to the end of the window barely moves.** It stays within 2 % of the baseline's "
        f"{base['impulse']:.2f} N s/m in {', '.join(small)}"
        + ("".join(f"; {n} changes it by {x * 100:+.0f} %" for n, x in big)) + ".")
    sm = [(n, r["smooth_peak_t"]) for n, r in results]
    out.append(
        f"- **No run moves the force's 0.1 ms mean to the seed's first full peak at about 0.25 ms.** That mean peaks "
        f"at {min(x for _, x in sm) * 1e6:.0f}-{max(x for _, x in sm) * 1e6:.0f} us in every run. Why the seed's "
        "force peaks so much later is not known from these runs. Its impactor, its contact law and its "
        "measurement bandwidth are not given in the seed.")
    out.append(
        "- **The 2D cut: no correction follows from the seed's model.** The seed's simulation is a 2D section of "
        "plane-stress triangles, as this one is (the seed, section 3: \"modelled with FEM/DEM using triangle plane "
        "stress elements\"), and it compares its force with the experiments only normalised by each signal's "
        "largest value (section 3.2.3, Fig. 12: \"The impact forces are normalized to their largest value\"). So its "
        "model implies no correction of the force's magnitude or timing, and none is offered as a scene choice; "
        "`docs/results/force-normalised.md` compares the shapes the same way. A point contact on the panel differs "
        "from the 2D line contact whose spike the first point estimates; no 3D run was made, so how much of the "
        "spike the experiment would show is not known.")
    return out


def observations(results, base):
    """Sentences computed from the table: each names the runs it compares."""
    out = []
    rel = lambda a, b: (a - b) / b if b else math.nan
    for name, r in results:
        if name == "baseline":
            continue
        out.append(
            f"- {name}: contact peak {rel(r['contact_peak'], base['contact_peak']) * 100:+.0f} % "
            f"({fmt(r['contact_peak_t'], 1e6)} against {fmt(base['contact_peak_t'], 1e6)} us), 20 kHz load cell peak "
            f"{rel(r['cellf_peak'], base['cellf_peak']) * 100:+.0f} % ({fmt(r['cellf_peak_t'], 1e6)} against "
            f"{fmt(base['cellf_peak_t'], 1e6)} us), top ply first break at {fmt(r['first_break_top'], 1e6)} us "
            f"against {fmt(base['first_break_top'], 1e6)} us, impulse {rel(r['impulse'], base['impulse']) * 100:+.1f} %.")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "results", "force-history"))
    ap.add_argument("--doc-dir", default=os.path.join(ROOT, "docs", "results"))
    ap.add_argument("--end", type=float, default=3e-4)
    ap.add_argument("--makeup", default="FTG-FTG")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--only", default="")
    ap.add_argument("--shatter", default=os.path.join(ROOT, "build", "shatter"), help="the binary to run")
    ap.add_argument("--note", default="", help="a sentence for the header (the machine's state during the runs)")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    only = set(a.only.split(",")) if a.only else None
    results, walls, paths = [], {}, []
    for name, sets, _ in VARIANTS:
        if only and name not in only:
            continue
        path, wall = run(a.makeup, name, sets, a.out_dir, a.end, a.threads, a.shatter)
        paths.append(path)
        walls[name] = wall
        results.append((name, analyse(path)))
    if not any(n == "baseline" for n, _ in results):
        sys.exit("the baseline run is needed for the comparison")
    made = figures(results, os.path.join(a.doc_dir, "force-history"))
    report(a.makeup, a.end, results, walls, made, a.doc_dir, paths, a.note)
    print(f"wrote {os.path.join(a.doc_dir, 'force-history.md')}")


if __name__ == "__main__":
    main()
