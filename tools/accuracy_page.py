"""docs/results/accuracy-cost.md from the beam's convergence study (tools/convergence.py report):
what accuracy costs in time, answered the way a user asks it. For each make-up and end time, and
each question (which ply breaks first, how long the impactor stays in contact, when each ply first
breaks, the peak force): the reference (the study's finest, smallest-step run), the spread over
the five meshes at 0.5 mm (the error floor), the cheapest configuration whose answer lies within
that floor of the reference, its minutes on 2 threads alone, how many runs give the stated
confidence and the minutes in all. Then the study's cost tables and figures.

The decisions (question_rows) are pure functions of the study's rows, tested against hand values
in tests/tools/accuracy_page_test.py."""
import math

import numpy as np

import convergence_report as cr

ORDER_HALF_WIDTH = 0.10   # the cracking order's probability to +-0.10 at 95 %
MEAN_SHARE = 0.10         # a quantity's mean to +-10 % at 95 %
Z95 = 1.96
SEED_FINE, SEED_SAFETY, SEEDS = 0.0005, 0.8, range(5)   # the study's mesh seeds: 0.5 mm, safety 0.8

QUESTIONS = [("order", "which ply breaks first"),
             ("contact_ms", "contact duration: until the force is zero for good (ms)"),
             ("first_break_top_us", "first break, top ply (us after contact)"),
             ("first_break_top_lower_us", "first break in the top ply's lower half (us after contact)"),
             ("first_break_bottom_us", "first break, bottom ply (us after contact)"),
             ("peak_force_kN", "peak impact force, raw (kN/m)")]


configurations = cr.configurations


def seconds_alone(timing, rows, makeup, cfg, stage):
    """Seconds of one run on 2 threads with nothing else running (None: not measured)."""
    text = cr.alone_seconds(timing, cr.row_of(rows, makeup, *cfg), stage)
    return None if text == "-" else float(text.lstrip("~"))


def order_runs(p):
    """Runs that give a proportion p to +-ORDER_HALF_WIDTH at 95 % (p (1 - p) at least 0.05, so
    that a proportion every mesh agreed on still asks for a sample)."""
    return math.ceil(Z95 ** 2 * max(p * (1 - p), 0.05) / ORDER_HALF_WIDTH ** 2)


def mean_runs(sd, mean):
    """Runs that give a mean to +-MEAN_SHARE of itself at 95 %."""
    return max(1, math.ceil((Z95 * sd / (MEAN_SHARE * abs(mean))) ** 2))


CUT_SHARE = 0.01   # a contact until this close to the runs' end (a share of it) is cut by the end


MIN_MESHES = 3   # meshes that make a floor


def floor_fine(rows, makeup, stage):
    """The size whose meshes give the floor: 0.5 mm where at least MIN_MESHES of its meshes reached
    the stage, else the finest size of the configurations that has them (at 5 ms the 1 mm meshes
    run first: the 0.5 mm ones cost twice the time), else 0.5 mm (too few meshes)."""
    sizes = sorted({c[0] for c in configurations(rows, makeup, stage)} | {SEED_FINE})
    have = [h for h in sizes if sum(1 for k in SEEDS if cr.pick(rows, makeup, h, SEED_SAFETY, k, stage)) >= MIN_MESHES]
    return SEED_FINE if SEED_FINE in have or not have else have[0]


def order_row(rows, makeup, stage, cfg):
    ref = cr.order_of_breaks(cr.pick(rows, makeup, *cfg[-1], 0, stage))
    at = floor_fine(rows, makeup, stage)
    orders = [cr.order_of_breaks(s) for s in (cr.pick(rows, makeup, at, SEED_SAFETY, k, stage) for k in SEEDS) if s]
    if len(orders) < MIN_MESHES:
        return dict(reference=ref, floor=f"{len(orders)} meshes run", cheapest=None, note="too few meshes for a floor")
    k = orders.count(ref)
    lo, hi = cr.wilson(k, len(orders))
    cheapest = next(c for c in cfg if cr.order_of_breaks(cr.pick(rows, makeup, *c, 0, stage)) == ref)
    return dict(reference=ref, floor=f"{ref}: {k} of {len(orders)} meshes{floor_size_text(at)} (95 % {lo:.2f}-{hi:.2f})",
                cheapest=cheapest, runs=order_runs(k / len(orders)),
                note=f"the probability to +-0.10 at 95 %; the meshes' spread is measured at {at * 1e3:g} mm only")


def floor_size_text(at):
    """What a floor measured at another size than 0.5 mm says of itself (the table's column is the
    0.5 mm meshes')."""
    return "" if at == SEED_FINE else f" at {at * 1e3:g} mm"


def value_row(rows, makeup, stage, cfg, key):
    ref = cr.pick(rows, makeup, *cfg[-1], 0, stage).get(key)
    at = floor_fine(rows, makeup, stage)
    seeds = [s.get(key) for s in (cr.pick(rows, makeup, at, SEED_SAFETY, k, stage) for k in SEEDS) if s]
    vals = [v for v in seeds if v is not None]
    if ref is None or len(vals) < len(seeds):
        occurs = f"occurs on {len(vals)} of {len(seeds)} meshes"
        return dict(reference=ref, floor=occurs, cheapest=None,
                    note="no value to converge: " + ("none at the reference" if ref is None else occurs))
    if len(vals) < MIN_MESHES:
        return dict(reference=ref, floor=f"{len(vals)} meshes run", cheapest=None, note="too few meshes for a floor")
    sd, mean = float(np.std(vals, ddof=1)), float(np.mean(vals))
    within = [c for c in cfg if (q := cr.pick(rows, makeup, *c, 0, stage).get(key)) is not None and abs(q - ref) <= 2 * sd]
    note = "the mean to +-10 % at 95 %" if mean else "the mean is zero"
    if mean and sd > abs(mean):
        note += (f"; the meshes scatter by more than the mean (sd / mean = {sd / abs(mean):.2g}, values "
                 f"{cr.fmt(min(vals))}-{cr.fmt(max(vals))}), so the answer is their distribution, not a value")
    if at != SEED_FINE:
        note += (f"; the floor is the {at * 1e3:g} mm meshes' spread (too few 0.5 mm meshes reached this time), which "
                 "may be wider than the finer meshes'")
    return dict(reference=ref, floor=f"sd {cr.fmt(sd)} (mean {cr.fmt(mean)}){floor_size_text(at)}", cheapest=within[0],
                runs=mean_runs(sd, mean) if mean else 1, note=note)


def question_rows(rows, timing, makeup, stage, end_ms=5.0):
    """One dict per question: reference, floor (text), cheapest configuration (fine, safety) or
    None, runs for the confidence, seconds per run on 2 threads alone (None: not measured) and
    a note; an empty list where the stage has fewer than two configurations. A contact that
    lasts at the reference to within CUT_SHARE of the runs' end (`end_ms`) is longer than the
    runs: no configuration answers it."""
    cfg = configurations(rows, makeup, stage)
    if len(cfg) < 2:
        return []
    out = []
    for key, label in QUESTIONS:
        if key == "contact_ms" and stage == "early":
            out.append(dict(question=label, reference=None, floor="-", cheapest=None,
                            note="asks for the 5 ms runs (the study's stages B1, B2, C; the midpoint series' B8, B9)"))
            continue
        if key == "peak_force_kN" and stage == "late":
            continue
        r = order_row(rows, makeup, stage, cfg) if key == "order" else value_row(rows, makeup, stage, cfg, key)
        if key == "contact_ms" and isinstance(r["reference"], float) and r["reference"] >= (1 - CUT_SHARE) * end_ms:
            r.update(reference=f"at least {cr.fmt(r['reference'])} (to the run's end)", cheapest=None,
                     note=f"the contact lasts to the end of the {end_ms:g} ms runs at the reference, so its duration "
                     "asks for longer runs")
        r["question"] = label
        if r["cheapest"]:
            r["seconds"] = seconds_alone(timing, rows, makeup, r["cheapest"], stage)
        out.append(r)
    return out


def minutes(s):
    return "-" if s is None else f"{s / 60:.1f}"


def question_table(rows, timing, makeup, stage):
    qs = question_rows(rows, timing, makeup, stage)
    if not qs:
        return []
    ref = configurations(rows, makeup, stage)[-1]
    out = [f"Reference: {ref[0] * 1e3:g} mm at safety {ref[1]:g}, mesh seed 0.", "",
           "| question | at the reference | spread over the meshes at 0.5 mm (or where it says) | cheapest within 2 sd of the reference "
           "| minutes per run (2 threads alone) | runs for the confidence | minutes in all | confidence |",
           "|---|---|---|---|---|---|---|---|"]
    for q in qs:
        ref_text = q["reference"] if isinstance(q["reference"], str) else cr.fmt(q["reference"])
        if not q["cheapest"]:
            out.append(f"| {q['question']} | {ref_text} | {q['floor']} | - | - | - | - | {q['note']} |")
            continue
        h, s = q["cheapest"]
        total = None if q["seconds"] is None else q["seconds"] * q["runs"]
        out.append(f"| {q['question']} | {ref_text} | {q['floor']} | {h * 1e3:g} mm, safety {s:g} | "
                   f"{minutes(q['seconds'])} | {q['runs']} | {minutes(total)} | {q['note']} |")
    return out


def series_sections(rows, timing, doc, early, late, mk, tag, png_stem):
    """One make-up's questions, error table and figure at each end time, for one series."""
    md = []
    for stage, when in (("early", early), ("late", late)):
        qt = question_table(rows, timing, mk, stage)
        if not qt:
            if stage == "late":
                how = ("(`/usr/bin/python3 tools/convergence.py run --stage B1`, then B2 and C)" if not tag else
                       "(this series takes one configuration there, the 1 mm case of stage B8)")
                md += [f"## {mk}{tag}, to {when * 1e3:g} ms", "",
                       "No two configurations of this series have reached 5 ms yet, so the contact duration has "
                       f"no answer here {how}.", ""]
            continue
        md += [f"## {mk}{tag}, to {when * 1e3:g} ms", "", "### Which mesh, which step, how many minutes", ""] + qt + [""]
        t = cr.cost_table(rows, mk, stage, timing)
        md += ["### Each configuration's error against the reference", ""] + t + [""]
        png = f"{png_stem}-{stage}.png"
        if cr.cost_figure(rows, timing, mk, stage, doc / png):
            md += [f"![{png}]({png})", ""]
    return md


def write_page(rows, timing, doc, early, late, revision, refinement_note, study="v2",
               meshes="mesh_seed 0-4 on the glass and the PVB", extra=()):
    """docs/results/accuracy-cost.md (study v2; accuracy-cost-<study>.md for a later study) and its
    figures from the study's rows."""
    page = "accuracy-cost" if study == "v2" else f"accuracy-cost-{study}"
    source = "convergence" if study == "v2" else f"convergence-{study}"
    md = ["# What accuracy costs in time" + ("" if study == "v2" else f", study {study}"), "",
          f"Generated by `/usr/bin/python3 tools/convergence.py report --study {study}` from the beam's convergence "
          f"study {study} (`{source}.md`; its runs, binary and scenes frozen at revision {revision}). The reference is "
          "the study's finest, smallest-step run; the error floor is 2 sd of a quantity over the five meshes at 0.5 mm "
          f"({meshes}), so a configuration within it of the reference is as good as "
          "the reference can tell. " + refinement_note, "",
          "Minutes are measured on 2 threads with nothing else of ours running (`tools/convergence.py time`, "
          "the study's own scenes, to 0.3 ms; to 5 ms they are that times the study's ratio of its 5 ms and 0.3 ms "
          "walls, marked ~ in the tables below). *Runs for the confidence*: the cracking order's probability to "
          "+-0.10 at 95 % (n = 1.96^2 p (1 - p) / 0.1^2, p (1 - p) at least 0.05), a value's mean to +-10 % at 95 % "
          "(n = (1.96 sd / 0.1 mean)^2), the meshes' sd standing for the run-to-run scatter. The glass strength's own "
          "scatter (the ensembles, `ensembles.md`) adds to it; these runs use the fixed strengths.", "",
          "The quick sweep a user runs on their own make-up is the app `accuracy-cost` (README, \"What accuracy "
          "costs\"); the page it wrote with the scenes before 2026-12-22 (2 and 1 mm, no Coulomb term) is "
          "`accuracy-cost-v0.md`.", ""]
    # The study's series: its main one, then each (tag, rows) of `extra` (another model's series,
    # tabulated alike, its minutes its own measurements).
    for tag, series in [("", rows)] + list(extra):
        slug = tag.strip().replace(" ", "-")
        for mk in sorted({r["makeup"] for r in series}):
            md += series_sections(series, timing, doc, early, late, mk, tag, f"{page}-{mk}" + (f"-{slug}" if slug else ""))
    (doc / f"{page}.md").write_text("\n".join(md) + "\n")
    print(f"wrote {doc / (page + '.md')}")
