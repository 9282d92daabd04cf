#!/usr/bin/python3
"""Where the glass plies of beam ensemble members first break, and how much of the top ply
breaks away from the impact: ensembles side by side (for instance without and with a flawless
interior, materials.NAME.fracture.strength.interior), member by member.

    /usr/bin/python3 tools/core_initiation.py OUT.md LABEL=DIR [LABEL=DIR ...] [--members N] [--until T]

DIR holds member-0001.h5 ... (`shatter ensemble` or `lg-impact --members`). Per member: each
ply's first broken joint (time, height, its strength, and whether it drew a surface flaw), the
top ply's broken joints and those at |x| >= 10 mm (away from the impactor), with the median
height of the latter. With --until T only the breaks up to T seconds count, and a member whose
run has not reached T is left out, so that ensembles run to different ends compare over the same
time. Every number is read from the members' results."""
import statistics
import sys
import tomllib
from pathlib import Path

AWAY = 0.010  # m: a break at |x| beyond this is away from the impactor (whose crushing zone is a few mm)


def body_names(scene_text):
    """The [[bodies]] names in scene order (the result's body ids)."""
    return [b["name"] for b in tomllib.loads(scene_text).get("bodies", [])]


def first_break(events, body, tensile, flaw):
    """(time, x, y, tensile strength, drew a flaw) of the body's first broken joint, or None."""
    rows = [i for i, b in enumerate(events["body"]) if b == body]
    if not rows:
        return None
    i = min(rows, key=lambda k: (events["time"][k], k))
    j = events["joint"][i]
    return (events["time"][i], events["x"][i], events["y"][i], tensile[j], bool(flaw) and flaw[j] > 0)


def top_breaks(events, body):
    """(all broken joints of the body, those at |x| >= AWAY, median height of the latter or None)."""
    rows = [i for i, b in enumerate(events["body"]) if b == body]
    away = [events["y"][i] for i in rows if abs(events["x"][i]) >= AWAY]
    return len(rows), len(away), (statistics.median(away) if away else None)


def until(events, t):
    """The events up to time t (all of them where t is None)."""
    keep = [i for i, s in enumerate(events["time"]) if t is None or s <= t]
    return {k: [v[i] for i in keep] for k, v in events.items()}


def member(path, up_to=None):
    """A member's first breaks and top-ply breaks up to `up_to` s; None where its run has not reached it."""
    import h5py
    with h5py.File(path, "r") as f:
        if up_to is not None and not (len(f["series/time"]) and f["series/time"][-1] >= up_to):
            return None
        scene = f["meta/scene"][()]
        names = body_names(scene.decode() if isinstance(scene, bytes) else str(scene))
        e = until({k: f["events/joint_breaks/" + k][()].tolist() for k in ("body", "time", "x", "y", "joint")}, up_to)
        tensile = f["mesh/joint_tensile_strength"][()].tolist()
        flaw = f["mesh/joint_flaw_share"][()].tolist() if "mesh/joint_flaw_share" in f else []
    top, bottom = names.index("top"), names.index("bottom")
    return dict(top=first_break(e, top, tensile, flaw), bottom=first_break(e, bottom, tensile, flaw),
                breaks=top_breaks(e, top))


def readable(path, up_to):
    """member(path, up_to), or None where the file is open for writing (a member still running)."""
    try:
        return member(path, up_to)
    except OSError as e:
        print(f"{path}: left out ({e.strerror or e})", file=sys.stderr)
        return None


def cell_break(b):
    if b is None:
        return "none"
    t, _, y, ft, drew = b
    return f"{t * 1e3:.4f} ms at y = {y * 1e3:.2f} mm, {ft / 1e6:.1f} MPa ({'drawn surface flaw' if drew else 'fixed strength'})"


def table(label, rows):
    out = [f"### {label}", "", "| member | top ply's first break | bottom ply's first break | top ply: broken joints | "
           "of them at abs(x) >= 10 mm (median height) |", "|---|---|---|---|---|"]
    for k, r in rows:
        n, away, med = r["breaks"]
        out.append(f"| {k} | {cell_break(r['top'])} | {cell_break(r['bottom'])} | {n} | {away}"
                   + (f" ({med * 1e3:.2f} mm)" if med is not None else "") + " |")
    bottom = sum(r["bottom"] is not None for _, r in rows)
    core = sum(r["bottom"] is not None and not r["bottom"][4] for _, r in rows)
    away = sum(r["breaks"][1] for _, r in rows)
    out += ["", f"The bottom ply breaks in {bottom} of {len(rows)} members ({core} of them first at a joint of fixed "
                f"strength); the top ply breaks {away} joints at abs(x) >= 10 mm in all."]
    return out


def main(argv):
    if "-h" in argv or "--help" in argv:
        print(__doc__)
        return
    members, up_to = 5, None
    if "--members" in argv:
        i = argv.index("--members")
        members = int(argv[i + 1])
        del argv[i:i + 2]
    if "--until" in argv:
        i = argv.index("--until")
        up_to = float(argv[i + 1])
        del argv[i:i + 2]
    if not argv or any(a.startswith("-") for a in argv) or any("=" not in a for a in argv[1:]):
        sys.exit(f"core_initiation.py: expected OUT.md LABEL=DIR..., got {argv!r}\n{__doc__}")
    out, pairs = Path(argv[0]), [a.split("=", 1) for a in argv[1:]]
    lines = ["# Where the tempered plies start to break: a flawed and a flawless interior", "",
             f"Generated by `/usr/bin/python3 tools/core_initiation.py {' '.join(sys.argv[1:])}` from the members' "
             "results (`events/joint_breaks`, `mesh/joint_tensile_strength`, `mesh/joint_flaw_share`). y is where the "
             "joint was when it broke: before the impact the bottom ply spans 0-8 mm and the top ply 9.52-17.52 mm, and "
             "the beam deflects (a break on the bottom ply's lower face late reads below 0).", ""]
    for label, d in pairs:
        rows = [(k, readable(Path(d) / f"member-{k:04d}.h5", up_to)) for k in range(1, members + 1)
                if (Path(d) / f"member-{k:04d}.h5").exists()]
        rows = [(k, r) for k, r in rows if r is not None]
        lines += table(f"{label} (`{d}`)", rows) + [""]
    out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
