#!/usr/bin/python3
"""Reports of the laminated glass beam runs (lg-impact), beside the seed's figures.

Usage: /usr/bin/python3 tools/lg_report.py [RESULTS_DIR] [--out DOCS_DIR]
  RESULTS_DIR  lg-impact's --out-dir (default results/lg-beam): <MAKEUP>/summary.json and
               the pictures of every make-up run
  DOCS_DIR     where the reports go (default docs/results): <MAKEUP>/report.md with its
               pictures copied beside it, and summary.md, the table across make-ups

The seed's numbers (validation.md section 6) are in SEED below; every disagreement gets a
sentence, and a cause only where a figure of the report shows it (otherwise it says the cause
is not known).
"""
import argparse
import glob
import json
import math
import os
import shutil
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lg_beam_scenes as g  # noqa: E402

SEED = {
    "speed_sim": {"ANG": (1680, 2100), "HSG": (1680, 2100), "FTG": (1700, 2125)},
    "speed_exp": {"ANG": (1889, 2333), "HSG": (1889, 2333), "FTG": (2100, 2625)},
    "top_through_ms": 0.025,          # ANG or HSG hit: the top ply cracks through in under this
    "ftg_first_peak_ms": 0.25,        # FTG hit: a full first force peak at about this time
    "ftg_plateau": 0.40,              # ... then a plateau at about 40 % of the peak
    "ftg_contact_min_ms": 2.69,       # ... and a contact duration above this
    "contact_exp_ms": {"FTG-ANG": "2.39", "FTG-FTG": "0.83 (bottom ply first) or 2.04"},
    "rf1_arrival_ms": 0.02,
    "crack": {"ANG": "cone crack, D1 about 10.5 mm, D2 about 16 mm", "HSG": "half cone",
              "FTG": "a triangle of two oblique cracks"},
}
C_PLANE_STRESS = 5400.6               # plane-stress P speed of glass, m/s (validation.md 1)
C_JOINTED = C_PLANE_STRESS * math.sqrt(0.84)  # the same in the jointed mesh (validation.md 1)


def ms(v):
    return "n/a" if v is None else f"{v * 1e3:.4g}"


def fmt(v, scale=1.0, digits=4):
    return "n/a" if v is None or isinstance(v, str) else f"{v * scale:.{digits}g}"


def remarks(s):
    mk = s["makeup"]
    top, bottom = mk.split("-")[:2]
    out = []
    c = s["contact"]
    fb = s["first_break"]
    t_top, t_bot = fb.get("top"), fb.get("bottom")
    # Wave speeds.
    lo, hi = SEED["speed_sim"][top]
    elo, ehi = SEED["speed_exp"][top]
    for w in s["wave_speeds"]:
        v = w.get("from_first_response")
        if v is None:
            out.append(f"No first clear extremum of the acceleration was found for {w['between']} (run too short).")
        elif v <= 0:
            out.append(f"The first clear extrema of the acceleration come out of order for {w['between']} (the "
                       f"farther point's first), so the seed's reading gives no speed there.")
        elif not (lo <= v <= hi):
            side = "above" if v > hi else "below"
            out.append(
                f"Read as the seed reads it (the lag between the first clear peaks or troughs of the vertical "
                f"acceleration), the speed {w['between']} is {v:.0f} m/s, {side} the seed's simulated {lo}-{hi} m/s "
                f"(experiment {elo}-{ehi}); why is not shown by this run (the cause is not known).")
        vp = w["from_acceleration"]
        if vp is not None and vp > 1.5 * C_JOINTED:
            cause = ("the slow motion the relaxation left (below the pick's threshold when its window opened, above "
                     "it before the front could arrive)" if mk.endswith("-rs") else "something other than the front")
            out.append(
                f"The P-front speed {w['between']} {vp:.0f} m/s, over 1.5 times the jointed-mesh P speed "
                f"{C_JOINTED:.0f} m/s, is not a wave front: one of the two first-arrival picks caught {cause}.")
        elif vp is not None and abs(vp / C_JOINTED - 1) > 0.15:
            und = {u["between"]: u["from_acceleration"] for u in (s.get("wave_speeds_undamped") or {}).get("speeds", [])}
            u = und.get(w["between"])
            head = (f"The P-front speed {w['between']} {vp:.0f} m/s differs from the jointed-mesh P speed "
                    f"{C_JOINTED:.0f} m/s by more than 15 %")
            # The undamped beam's pick finds the P speed where it lies within 15 % of the range from the
            # jointed mesh's (10 E joints) to the continuum's plane-stress speed (raised joint penalties,
            # README "Exact fracture energy", stiffen the mesh toward the latter): then the damping is
            # what the damped pick shows.
            if u is not None and 0.85 * C_JOINTED <= u <= 1.15 * C_PLANE_STRESS:
                out.append(
                    f"{head}: with the seed's damping (beta = 1) the glass is a Kelvin-Voigt medium whose short waves "
                    f"outrun c_P, so the first-arrival pick catches a damped precursor (the same beam without the "
                    f"glass's damping gives {u:.0f} m/s by the same pick, summary.json wave_speeds_undamped).")
            elif u is not None:
                out.append(
                    f"{head}. The same beam without the glass's damping gives {u:.0f} m/s by the same pick "
                    f"(summary.json wave_speeds_undamped), outside 15 % of the P speeds {C_JOINTED:.0f}-"
                    f"{C_PLANE_STRESS:.0f} m/s (jointed mesh to continuum) too, so this run does not show that "
                    f"the damping is the cause; the cause is not known.")
            else:
                out.append(f"{head}; this run has no undamped companion (lg-impact --undamped-speeds), so the cause is "
                           f"not shown by it.")
    unpicked = [p["name"] for p in s["points"] if p.get("arrival_acceleration") is None]
    fp = s.get("front_pick") or {}
    base = (fp.get("speeds_by_level") or [{}])[0].get("level")
    if fp.get("level") is not None and base is not None and fp["level"] > 1.5 * base:
        ladder = "; ".join(
            f"{e['level']:.0e}: " + " / ".join("n/a" if v is None else f"{v:.0f}" for v in e["speeds"])
            for e in fp["speeds_by_level"])
        out.append(
            f"The P front is picked at {fp['level']:.0e} of the largest acceleration, not {base:.0e}: before contact "
            f"the reference points already move at {fp['motion_before_contact']:.2g} of it (the slow motion the "
            f"relaxation left, see the line above the table), and the pick stands ten times above that. The damped "
            f"front spreads, so its speed falls with the level (this run, by level: {ladder} m/s); compare it with a "
            f"run without residual stress at the same level (summary.md).")
    if mk.endswith("-rs") and unpicked:
        where = "" if len(unpicked) == len(s["points"]) else " at " + ", ".join(unpicked)
        first = unpicked[0]
        early = early_acceleration(s["result"], first)
        measured = (f"{mk}: {early[0]:.3g} m/s^2 at {first} in the first 5 us, {early[1]:.2g} of its peak, against "
                    "3e-6 m/s^2 without residual stress" if early else "the result file was not readable here")
        out.append(
            f"No P front was picked{where}: the prestressed beam is not fully at rest at t = 0. Its relaxation (the line "
            "above the table) leaves slow motion of the beam (its bending where the plies carry different fields, "
            "the plies' axial motion in the clamps), and before "
            "contact the reference points already accelerate above every level of the pick (1e-6 to 1e-3 of the "
            f"largest acceleration, by decades; {measured}). The stress amplitude of that motion (in the relaxation line) is "
            "what the field's equilibrium still lacks.")
    p1 = next((p for p in s["points"] if p["name"] == "RF1"), None)
    if p1 and p1["arrival_acceleration"] is not None and c["first"] is not None:
        t1 = p1["arrival_acceleration"] - c["first"]
        out.append(
            f"First arrival at RF1 {t1 * 1e3:.4f} ms after first contact, against the seed's 0.02 ms: the seed's Eq 30 "
            f"estimate (0.021 ms) uses its c_l = 5654 m/s; in plane stress the glass path alone takes 0.0144 ms "
            f"(0.0157 ms at the jointed speed) and the interlayer adds up to d/c_P(PVB) = 0.0106 ms (plane strain) "
            f"where the PVB has several elements through its thickness; with one element it couples the plies at once.")
    # Breakage order and times.
    if t_top is not None and (t_bot is None or t_top < t_bot):
        order = "top ply first"
    elif t_bot is not None:
        order = "bottom ply first"
        out.append("The bottom ply broke first, unlike every run of the seed (which always breaks the top ply "
                   "first) but like some of the experiments.")
    else:
        order = "no ply broke"
    if top in ("ANG", "HSG") and t_top is not None and c["first"] is not None:
        dt = t_top - c["first"]
        if dt > SEED["top_through_ms"] * 1e-3:
            out.append(f"The {top} top ply first broke {dt * 1e3:.4f} ms after contact, later than the seed's "
                       f"under 0.025 ms for cracking through: check the fine-zone size (first break needs the "
                       f"contact stress resolved).")
    e = s.get("seed_force") or {}
    if top == "FTG" and e.get("time_of_full_peak") is not None and e.get("first") is not None:
        tp = e["time_of_full_peak"] - e["first"]
        if abs(tp * 1e3 - SEED["ftg_first_peak_ms"]) > 0.1:
            out.append(f"The force's 0.1 ms mean (its full peak, which the local contact spike does not reach) peaks "
                       f"{tp * 1e3:.3f} ms after contact, against the seed's full first peak at about 0.25 ms; the "
                       f"raw peak at {ms(c['time_of_peak'])} ms is the local line contact (docs/results/force-history.md "
                       f"shows that for FTG-FTG at 0.5 mm); why the full peak comes earlier than the seed's is not "
                       f"known.")
        pf = e.get("plateau_fraction")
        if pf is not None and abs(pf - SEED["ftg_plateau"]) > 0.15:
            out.append(f"After the full peak, over the contact only, the force's 0.1 ms mean sits at a median "
                       f"{pf * 100:.0f} % of that peak, against the seed's plateau of about 40 %.")
    d1 = c.get("first_episode")
    if d1 is not None:
        d1 *= 1e3
        if c.get("episodes", 1) > 1:
            out.append(f"The force first drops to zero (for more than 0.2 ms) {d1:.3g} ms after first contact; the "
                       f"impactor touches the broken beam again later ({c['episodes']} contact episodes), which the "
                       f"seed's contact duration (until the force drops to zero) does not count.")
        elif c["at_end"]:
            out.append(f"Still in contact at the end of the run ({s['end_time'] * 1e3:.3g} ms): the contact "
                       f"duration is at least {d1:.3g} ms.")
        dz = e.get("duration")
        if top == "FTG" and dz is not None:
            lasted = (f"at least {dz * 1e3:.3g} ms (still in contact at the end of the run)" if c.get("at_end")
                      else f"{dz * 1e3:.3g} ms")
            out.append(f"By the seed's definition (until the force drops to zero for good) the contact lasted "
                       f"{lasted} over {c.get('episodes', 1)} episodes, against above 2.69 ms in the seed's "
                       f"simulation" + (f" and {SEED['contact_exp_ms'][mk.replace('-rs', '')]} ms measured"
                                        if mk.replace('-rs', '') in SEED['contact_exp_ms'] else "") + ".")
        elif top != "FTG" and not c["at_end"]:
            by_seed = (f"{dz * 1e3:.3g} ms by the seed's definition (until the force drops to zero for good), the "
                       f"first episode {d1:.3g} ms" if dz is not None else f"{d1:.3g} ms (the first episode)")
            out.append(f"Contact lasted {by_seed}; the seed gives no number for {mk.replace('-rs', '')} (only that its "
                       f"simulations overestimate the experiments' durations), so there is none to compare.")
    if s.get("balance_error_max") is not None and s["balance_error_max"] > 0.02:
        out.append(f"The energy balance error reached {s['balance_error_max'] * 100:.2g} % of the input energy "
                   f"(bound 2 %).")
    return order, out


def fragments_text(s, body):
    for p in s.get("fragments", []):
        if p["body"] == body:
            return f"{p['count']} (median {p['median_mm']:.3g} mm, largest {p['largest_mm']:.3g} mm; per size bin " \
                   f"<0.5/0.5/1/2/4/8/16/>=32 mm: {'/'.join(str(v) for v in p['histogram'])})"
    return "n/a"


def relaxation_lines(s):
    """The run log's lines on the residual stress relaxation (empty without residual stress)."""
    log = os.path.splitext(s["result"])[0] + ".log"
    if not os.path.exists(log):
        return []
    out = []
    with open(log) as f:
        for line in f:
            if "residual stress:" in line:
                out.append(line.split("] ", 3)[-1].strip())
    return out


def scene_drift(s):
    """A banner where the run's own scene (/meta/scene of its result) has another fine zone or
    Coulomb term than tools/lg_beam_scenes.py writes now (none where they agree or the result
    is not at hand)."""
    path = s["result"] if os.path.isabs(s["result"]) else os.path.join(os.path.dirname(__file__), "..", s["result"])
    return scene_drift_of(path)


def scene_drift_of(path, what="This run's scene"):
    """scene_drift for the result file at `path`."""
    import h5py
    if not os.path.exists(path):
        return []
    with h5py.File(path, "r") as f:
        return scene_drift_of_text(f["meta/scene"][()].decode(), what)


def scene_drift_of_text(text, what="This run's scene"):
    """scene_drift for a result's own scene (its /meta/scene, TOML text): each ply's fine zone
    against the one the generator writes now for the ply's glass, and the Coulomb term."""
    scene = tomllib.loads(text)
    bodies = {b["name"]: b for b in scene["bodies"]}
    plies = [p for p in ("top", "bottom") if p in bodies]
    now = {p: g.fine_half(bodies[p].get("material", "")) for p in plies}
    had = {p: g.fine_zone(scene, p)[0] for p in plies}
    mu = max(m.get("fracture", {}).get("shear_friction", 0.0) for m in scene["materials"].values())
    if all(abs(had[p] - now[p]) < 1e-9 for p in plies) and abs(mu - g.SHEAR_FRICTION) < 1e-12:
        return []
    def zones(z):
        return ", ".join(f"the {p} ply's |x| < {z[p] * 1e3:g} mm" for p in plies)
    return [f"> **Made with an earlier scene.** {what} has the fine zones {zones(had)} and "
            f"fracture.shear_friction = {mu:g} in its glass; tools/lg_beam_scenes.py now writes {zones(now)} "
            f"and {g.SHEAR_FRICTION:g} (README, \"The scenes' changes of 2026-12-22\" and \"The scenes' change of "
            "2026-12-25\"). The figures below are of that scene; what the changes do is in "
            "`docs/results/convergence.md` (0.3 ms) and `docs/results/convergence-v3.md` (stage C9, 5 ms).", ""]


def report(s, src, dst, drift):
    mk = s["makeup"]
    top, bottom = mk.split("-")[:2]
    os.makedirs(dst, exist_ok=True)
    order_of = {"force.png": 0, "reference.png": 1, "energy.png": 2}
    pics = sorted((os.path.basename(p) for p in glob.glob(os.path.join(src, "*.png"))),
                  key=lambda n: (order_of.get(n, 3), n))
    for p in pics:
        shutil.copy(os.path.join(src, p), os.path.join(dst, p))
    order, notes = remarks(s)
    r = s["run"]
    c = s["contact"]
    L = [f"# {mk}: laminated glass beam, {top} on the impact side, {bottom} below", ""] + drift
    L.append(f"Run: fine zone {fmt(r['fine_size'], 1e3)} mm, {r['triangles']} triangles, dt {r['dt']:.4g} s, "
             f"{r['steps']} steps to {s['end_time'] * 1e3:.4g} ms, stepping time {r['wall_seconds']:.0f} s on "
             f"{r['threads']} thread(s); impactor {r['impactor_mass_per_thickness']:.2f} kg per m of thickness at 5 m/s. "
             f"Result: `{s['result']}`.")
    msc = r.get("mass_scaling")
    if msc:
        L.append("")
        L.append(f"Selective mass scaling (`time.mass_scaling`, engine/setup/mass_scaling.h): stable step "
                 f"{msc['stable_step']:.4g} s asked, {msc['triangles']} triangles given "
                 f"{msc['added_mass']:.4g} kg/m ({100 * msc['added_mass'] / msc['total_mass']:.3g} % of the "
                 f"total mass {msc['total_mass']:.4g} kg/m).")
    L.append("")
    relax = relaxation_lines(s)
    if relax:
        L.append("Residual stress, relaxed to equilibrium before t = 0 (from the run log):")
        L.append("")
        L += [f"> {line}" for line in relax]
        L.append("")
    L.append("| quantity | shatter | seed (simulation) | seed (experiment) |")
    L.append("|---|---|---|---|")
    L.append(f"| peak impact force (kN/m) | {fmt(c['peak_force'], 1e-3)} at {ms(c['time_of_peak'])} ms | | |")
    if isinstance(c.get("largest_force"), (int, float)):
        # The largest force over every step (probes/impact/peak), not only at the samples above.
        L.append(f"| largest impact force over every step (kN/m) | {fmt(c['largest_force'], 1e-3)} in the sample "
                 f"interval ending {ms(c['time_of_largest'])} ms | | |")
    cd = ms(c.get("first_episode", c["duration"])) + (" (still in contact)" if c["at_end"] and c.get("episodes", 1) == 1 else "")
    if c.get("episodes", 1) > 1:
        cd += f" (then {c['episodes'] - 1} more contact episode(s), last force at {ms(c['last'])} ms)"
    if isinstance(s.get("released_at"), (int, float)):
        cd += (f" (the run ended at {ms(s['released_at'])} ms, once the impactor had no force for the scene's "
               "time.stop.zero_for: later contact is not simulated)")
    L.append(f"| contact duration, first contact until the force drops to zero (ms) | {cd} | "
             f"{'> 2.69' if top == 'FTG' else 'overestimated'} | {SEED['contact_exp_ms'].get(mk.replace('-rs', ''), '')} |")
    fb = s["first_break"]
    L.append(f"| first break, top ply (ms) | {ms(fb.get('top'))} | {'< 0.025 after contact' if top != 'FTG' else 'after the first peak'} | |")
    L.append(f"| first break, bottom ply (ms) | {ms(fb.get('bottom'))} | after the top ply | sometimes first |")
    L.append(f"| breakage order | {order} | top ply first | either |")
    for p in s["points"]:
        L.append(f"| {p['name']}: max principal stress (MPa) | {fmt(p['max_principal_stress'], 1e-6)} at "
                 f"{ms(p['time_of_max_stress'])} ms | | |")
        L.append(f"| {p['name']}: max acceleration (km/s^2) | {fmt(p['max_acceleration'], 1e-3)} at "
                 f"{ms(p['time_of_max_acceleration'])} ms | | |")
        L.append(f"| {p['name']}: first arrival / initial response (ms) | {ms(p['arrival_acceleration'])} / "
                 f"{ms(p['arrival_stress'])} | {'0.02' if p['name'] == 'RF1' else ('0.14-0.165' if p['name'] == 'RF3' else '')} | |")
    lo, hi = SEED["speed_sim"][top]
    elo, ehi = SEED["speed_exp"][top]
    und = {u["between"]: u["from_acceleration"] for u in (s.get("wave_speeds_undamped") or {}).get("speeds", [])}
    for w in s["wave_speeds"]:
        L.append(f"| wave speed {w['between']} (m/s): P front / initial response | {fmt(w['from_acceleration'], 1, 5)} / "
                 f"{fmt(w['from_stress'], 1, 5)} | {lo}-{hi} | {elo}-{ehi} |")
        if und.get(w["between"]):
            L.append(f"| wave speed {w['between']} (m/s): P front without the glass's damping (2 mm, 0.12 ms) | "
                     f"{fmt(und[w['between']], 1, 5)} | | |")
    L.append(f"| broken glass joints, torn PVB elements | {s['broken_joints']}, {s['dead_elements']} | | |")
    L.append(f"| energy balance error (max, of input {s['input_energy']:.4g} J/m) | "
             f"{s['balance_error_max'] * 100:.3g} % | | |")
    L.append(f"| fragments, top ply (size = sqrt(area)) | {fragments_text(s, 'top')} | | |")
    L.append(f"| fragments, bottom ply | {fragments_text(s, 'bottom')} | | |")
    L.append(f"| crack pattern, top ply | see the pictures | {SEED['crack'][top]} | |")
    L.append("")
    L.append("## Where we disagree with the seed, and why")
    L.append("")
    L += [f"- {n}" for n in notes] or ["- No disagreement beyond the bounds checked."]
    L.append("")
    L.append("## Pictures")
    L.append("")
    for p in pics:
        L.append(f"![{p}]({p})")
        L.append("")
    with open(os.path.join(dst, "report.md"), "w") as f:
        f.write("\n".join(L))
    return order, notes


def early_acceleration(result, point, window=5e-6):
    """The largest |a| at a reference point in the first `window` seconds and its ratio to the
    point's peak, from the result file (None without h5py or the file)."""
    try:
        import h5py
        with h5py.File(result, "r") as f:
            t = f["/series/time"][:]
            ax = f[f"/series/sensors/{point}/acceleration_x"][:]
            ay = f[f"/series/sensors/{point}/acceleration_y"][:]
    except (ImportError, OSError, KeyError):
        return None
    a = [math.hypot(x, y) for x, y in zip(ax, ay)]
    first = max((v for v, tt in zip(a, t) if tt < window), default=0.0)
    peak = max(a, default=0.0)
    return (first, first / peak) if peak > 0 else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", nargs="?", default="results/lg-beam")
    ap.add_argument("--out", default="docs/results")
    ap.add_argument("--also", default=None,
                    help="results of the same make-ups at another resolution: compared in the summary, no reports")
    a = ap.parse_args()
    rows = []
    for js in sorted(glob.glob(os.path.join(a.results, "*", "summary.json"))):
        with open(js) as f:
            s = json.load(f)
        src = os.path.dirname(js)
        drift = scene_drift(s)
        order, notes = report(s, src, os.path.join(a.out, s["makeup"]), drift)
        rows.append((s, order, notes, drift))
    if not rows:
        raise SystemExit(f"lg_report: no <MAKEUP>/summary.json under {a.results}")
    L = ["# Laminated glass beam: all make-ups beside the seed", "",
         "Generated by `tools/lg_report.py` from the lg-impact results; each make-up has its report "
         "(`<MAKEUP>/report.md`). Seed figures from validation.md section 6. Speeds: P front (first arrival of "
         "|a|) and the seed's reading (the lag between the first clear peaks or troughs of a_y), RF1-RF2 and "
         "RF2-RF3. Contact: by the seed's definition, until the force of the impactor against every body drops "
         "to zero for good.", "",
         "| make-up | fine (mm) | end (ms) | peak force (kN/m) | t peak (ms) | top / bottom first break (ms) | order "
         "| contact (ms) | P front speeds (m/s) | seed-reading speeds (m/s) | seed sim speeds | seed exp speeds "
         "| fragments top / bottom | wall (s) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s, order, notes, _ in rows:
        top = s["makeup"].split("-")[0]
        nfrag = {p["body"]: p["count"] for p in s.get("fragments", [])}
        c = s["contact"]
        sp = " / ".join(fmt(w["from_acceleration"], 1, 4) for w in s["wave_speeds"])
        si = " / ".join("out of order" if (w.get("from_first_response") or 1) <= 0
                        else fmt(w.get("from_first_response"), 1, 4) for w in s["wave_speeds"])
        lo, hi = SEED["speed_sim"][top]
        elo, ehi = SEED["speed_exp"][top]
        e = s.get("seed_force") or {}
        cd = ms(e.get("duration", c.get("first_episode", c["duration"]))) + ("+" if c["at_end"] else "")
        L.append(f"| [{s['makeup']}]({s['makeup']}/report.md) | {fmt(s['run']['fine_size'], 1e3)} | "
                 f"{s['end_time'] * 1e3:.3g} | {fmt(c['peak_force'], 1e-3)} | {ms(c['time_of_peak'])} | "
                 f"{ms(s['first_break'].get('top'))} / {ms(s['first_break'].get('bottom'))} | {order} | {cd} | {sp} | {si} "
                 f"| {lo}-{hi} | {elo}-{ehi} | {nfrag.get('top', 'n/a')} / {nfrag.get('bottom', 'n/a')} "
                 f"| {s['run']['wall_seconds']:.0f} |")
    L.append("")
    drift = [s_["makeup"] for s_, _, _, d in rows if d]
    if drift:
        L.append(f"Made with an earlier scene ({len(drift)} of {len(rows)}: {', '.join(drift)}): their fine zone or "
                 "Coulomb term is not what tools/lg_beam_scenes.py writes now; each report says which.")
        L.append("")
    L.append("Contact: first contact until the impactor's force is zero for good; + still in contact at the end.")
    L.append("")
    L.append("Each report's sentences give their own figures and name the run or page that shows a cause; "
             "where none does, they say the cause is not known. What sets the early force: "
             "docs/results/force-history.md; the six make-ups' force normalised: docs/results/force-normalised.md.")
    L.append("")
    L.append("Disagreements particular to each make-up:")
    L.append("")
    common = ("Initial-response speed", "The P-front speed", "First arrival at RF1", "The force first drops to zero")
    for s, order, notes, _ in rows:
        own = [n for n in notes if not n.startswith(common)]
        L.append(f"- **{s['makeup']}**: " + (" ".join(own) if own else "none beyond the common ones."))
    # Every run known: (make-up, fine size) -> (summary, order); the reported ones and --also.
    runs = {(s["makeup"], s["run"]["fine_size"]): (s, order) for s, order, _, _ in rows}
    if a.also:
        for js in sorted(glob.glob(os.path.join(a.also, "*", "summary.json"))):
            with open(js) as f:
                s = json.load(f)
            key = (s["makeup"], s["run"]["fine_size"])
            if key not in runs:
                runs[key] = (s, remarks(s)[0])
    resolution = sorted({mk for mk, _ in runs if sum(1 for m, _ in runs if m == mk) > 1})
    if resolution:
        L += ["", "## Resolution: the same make-up at two fine-zone sizes", "",
              "What the mesh changes (the conclusions a make-up supports should not depend on it).", "",
              "| make-up | fine (mm) | peak force (kN/m) | top / bottom first break (ms) | order | contact (ms) "
              "| fragments top / bottom | broken joints | balance error | wall (s) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for mk in resolution:
            for (m, fine), (s, order) in sorted(runs.items()):
                if m != mk:
                    continue
                nfrag = {p["body"]: p["count"] for p in s.get("fragments", [])}
                c = s["contact"]
                L.append(f"| {mk} | {fmt(fine, 1e3)} | {fmt(c['peak_force'], 1e-3)} | "
                         f"{ms(s['first_break'].get('top'))} / {ms(s['first_break'].get('bottom'))} | {order} | "
                         f"{ms(c.get('first_episode', c['duration']))} | {nfrag.get('top', 'n/a')} / "
                         f"{nfrag.get('bottom', 'n/a')} | {s['broken_joints']} | {s['balance_error_max'] * 100:.2g} % | "
                         f"{s['run']['wall_seconds']:.0f} |")
        changed = []
        for mk in resolution:
            sizes = sorted((fine, runs[(m, fine)][1]) for m, fine in runs if m == mk)
            if len({o for _, o in sizes}) > 1:
                changed.append(f"{mk} ({', '.join(f'{o} at {fmt(f, 1e3)} mm' for f, o in sizes)})")
        if changed:
            L += ["", "The breakage order changes with the mesh for " + "; ".join(changed) + ". The stress under the impactor "
                  "head decides whether a strong top ply (FTG, 150 MPa) cracks at impact, and the mesh does not "
                  "resolve that contact: by Hertz, a 40 mm steel cylinder pressed on glass with 350 kN/m has a contact "
                  "half-width of about 0.6 mm (E* = 55 GPa), below even the 1 mm zone. The finer run is the one to "
                  "trust, and a conclusion on the order needs the 0.5 mm runs to confirm it."]
    # Residual stress against none at the same resolution.
    # (Where the make-up ran without residual stress only at another size, that run, labelled.)
    pairs = []
    for mk, fine in runs:
        if not mk.endswith("-rs"):
            continue
        plain = mk.replace("-rs", "")
        same = (plain, fine) if (plain, fine) in runs else None
        other = sorted((k for k in runs if k[0] == plain), key=lambda k: abs(k[1] - fine))
        if same or other:
            pairs.append((same or other[0], (mk, fine)))
    pairs.sort()
    if pairs:
        L += ["", "## Residual stress against none (the seed's stated shortcoming)", "",
              "With residual stress every ply has the glass's own strength (45 MPa) and HSG/FTG plies carry the "
              "tempering field; without it, Table 1's strengths. The seed always breaks the top ply first; the "
              "experiments sometimes break the bottom ply first, which shortens the contact; FTG dices.", "",
              "| make-up | order (none / rs) | top first break (ms) | bottom first break (ms) | contact (ms) "
              "| fragments top (none / rs) | fragments bottom (none / rs) | median fragment size top (mm) |",
              "|---|---|---|---|---|---|---|---|"]
        for mk_key, rk_key in pairs:
            s0, o0 = runs[mk_key]
            s1, o1 = runs[rk_key]
            mk = (f"{mk_key[0]} ({fmt(mk_key[1], 1e3)} mm)" if mk_key[1] == rk_key[1] else
                  f"{mk_key[0]} ({fmt(mk_key[1], 1e3)} mm; with residual stress {fmt(rk_key[1], 1e3)} mm)")
            f0 = {p["body"]: p for p in s0.get("fragments", [])}
            f1 = {p["body"]: p for p in s1.get("fragments", [])}
            def g(f, b, k):
                return f[b][k] if b in f else "n/a"
            def c(s):
                return ms(s["contact"].get("first_episode", s["contact"]["duration"]))
            L.append(f"| {mk} | {o0} / {o1} | {ms(s0['first_break'].get('top'))} / {ms(s1['first_break'].get('top'))} "
                     f"| {ms(s0['first_break'].get('bottom'))} / {ms(s1['first_break'].get('bottom'))} "
                     f"| {c(s0)} / {c(s1)} | {g(f0, 'top', 'count')} / {g(f1, 'top', 'count')} "
                     f"| {g(f0, 'bottom', 'count')} / {g(f1, 'bottom', 'count')} "
                     f"| {fmt(g(f0, 'top', 'median_mm'))} / {fmt(g(f1, 'top', 'median_mm'))} |")
    # Reports under DOCS_DIR that this run did not write: from earlier runs (their headers say which).
    made = {s["makeup"] for s, _, _, _ in rows}
    stale = sorted(os.path.basename(os.path.dirname(p)) for p in glob.glob(os.path.join(a.out, "*", "report.md"))
                   if os.path.basename(os.path.dirname(p)) not in made)
    if stale:
        L += ["", "Not in this table: the reports of " + ", ".join(f"[{m}]({m}/report.md)" for m in stale) +
              ", made by earlier runs and binaries (each report's first lines give its run); they are not "
              "regenerated from " + f"`{a.results}`" + "."]
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "summary.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print(f"reports in {a.out}/<MAKEUP>/report.md, table in {a.out}/summary.md")


if __name__ == "__main__":
    main()
