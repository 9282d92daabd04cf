"""Does the fine zone's edge, or the mesh, stop the long crack of the 1 mm ensembles?

The v2 ensembles' members (fine zone |x| < 150 mm) break the top ply along a horizontal line just
above its lower face, out to 138-148 mm (docs/results/crack-zones.md). This compares FTG-ANG
members 1-6 as the ensemble ran them with the same members (the same strength seeds) on two other
meshes: the fine zone widened to |x| < 250 mm (Gmsh meshes the centre anew), and the 150 mm zone
with its interior nodes moved at random (mesh_seed 1 on the glass and the PVB); and on the
ensemble's mesh without the top ply's tempering stress.

    /usr/bin/python3 tools/zone_edge.py run      # the runs (results/zone-edge, about 5 min each)
    /usr/bin/python3 tools/zone_edge.py report   # docs/results/zone-edge.md and its figures

The runs use the ensembles' frozen binary and scenes (results/ens-bin-v2), one thread each."""
import argparse
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from crack_zones import BAND_MIN, band, top_ply_breaks as member  # noqa: E402

PLIES = {"top": (0.00952, 0.01752), "pvb": (0.008, 0.00952), "bottom": (0.0, 0.008)}  # m, as the scenes
BIN = ROOT / "results" / "ens-bin-v2"
OUT = ROOT / "results" / "zone-edge"
MEMBERS = 6
EARLY = 3e-4                    # s: the ensembles' end; every comparison is made by then
CASES = [("ensemble", "as the ensemble ran them: zone |x| < 150 mm, Gmsh's mesh (mesh_seed 0)",
          ROOT / "results" / "lg-ensembles-1mm-v2" / "FTG-ANG-ensemble", []),
         ("zone 250 mm", "the fine zone widened to |x| < 250 mm, Gmsh's mesh", OUT / "w250-ens" / "FTG-ANG-ensemble",
          [a for b, (lo, hi) in PLIES.items() for a in ("--set", f"bodies.{b}.refine.0.min=[-0.25,{lo}]",
                                                       "--set", f"bodies.{b}.refine.0.max=[0.25,{hi}]")]
          + ["--end-time", "6e-4", "--checkpoint-every", "1e-4"]),
         ("mesh seed 1", "zone |x| < 150 mm, interior nodes moved at random (mesh_seed 1)", OUT / "m1-ens" / "FTG-ANG-ensemble",
          [a for b in PLIES for a in ("--set", f"bodies.{b}.mesh_seed=1")]),
         ("no tempering stress", "zone |x| < 150 mm, Gmsh's mesh, the top ply's tempering stress off (mid-plane tension "
          "1 Pa instead of 40 MPa)", OUT / "rs0-ens" / "FTG-ANG-ensemble",
          ["--set", "bodies.top.residual_stress.mid_plane_tension=1"]),
         ("zone 50 mm", "the scenes before 2026-12-22: zone |x| < 50 mm (the v1 ensembles, results/lg-ensembles-1mm, "
          "the Coulomb term by --set)", ROOT / "results" / "lg-ensembles-1mm" / "FTG-ANG-ensemble", None)]


def run():
    for name, _, d, sets in CASES:
        if not sets:  # the ensembles' own members (None: an earlier study's, not rerun)
            continue
        cmd = [str(BIN / "lg-impact"), "FTG-ANG", "--scenes", str(BIN / "scenes"), "--members", str(MEMBERS),
               "--first-seed", "1", "--fine", "0.001", "--jobs", "1", *sets,
               "--out-dir", str(d.parent)]
        print(" ".join(cmd), flush=True)
        if "--end-time" not in sets:
            cmd[-2:-2] = ["--end-time", "3e-4"]
        if subprocess.call(cmd) != 0:
            return 1
    return 0


def figure(m, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    fig, ax = plt.subplots(figsize=(12, 2.6))
    with h5py.File(m["path"], "r") as f:
        nodes, J = f["mesh/nodes"][:], f["mesh/joints"][:]
        bj, bb = f["events/joint_breaks/joint"][:], f["events/joint_breaks/body"][:]
        bt = f["events/joint_breaks/time"][:]
    sel = bb == 0
    lines = np.stack([nodes[J[bj[sel], 0]], nodes[J[bj[sel], 1]]], axis=1) * 1e3
    lc = LineCollection(lines, lw=1.4, array=bt[sel] * 1e3, cmap="viridis")
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, label="break time (ms)")
    ax.axvline(m["zone"] * 1e3, color="C3", lw=0.8, ls="--", label="fine zone's edge")
    ax.axvline(-m["zone"] * 1e3, color="C3", lw=0.8, ls="--")
    ax.set_xlim(-160, 260)
    ax.set_ylim(m["face"] * 1e3 - 0.5, m["face"] * 1e3 + 8.5)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)


def interface_at_end(path):
    """The top ply's interface to the PVB at the result's end: (damaged, broken) length, m."""
    with h5py.File(path, "r") as f:
        g = f["series/interfaces/top-pvb"]
        return float(g["damaged_length"][-1]), float(g["broken_length"][-1])


def band_end(b):
    """Where a band ends, mm ("-" where the broken horizontal joints are fewer than a band)."""
    return fmt_mm(b["far"]) if b["length"] >= BAND_MIN else "-"


def fmt_mm(v):
    return "-" if v is None else f"{v * 1e3:.0f}"


def report(doc):
    doc.mkdir(parents=True, exist_ok=True)
    md = ["# The long crack of the 1 mm ensembles: the zone's edge or the mesh?", "",
          "Generated by `/usr/bin/python3 tools/zone_edge.py report` from the runs of `tools/zone_edge.py run` "
          "(FTG-ANG, the v2 ensembles' scene `FTG-ANG-weibull`, strength seeds 1-6, 1 mm, to 0.3 ms, the 250 mm zone's "
          "members on to 0.6 ms; the ensembles' frozen binary, one thread each). Every column is read at 0.3 ms; in "
          "brackets, where a run went on, the same at its end. A *band* is at least 10 mm of broken horizontal joints (within 20 degrees "
          "of the x axis) in the top ply beyond |x| = 20 mm, away from the cone under the impactor.", ""]
    rows, members = [], {}
    for name, text, d, _ in CASES:
        ms = []
        for k in range(1, MEMBERS + 1):
            p = d / f"member-{k:04d}.h5"
            st = d / f"member-{k:04d}.status"
            if not p.exists() or not st.exists() or "done" not in st.read_text():
                continue
            m = member(p)
            m["path"] = p
            ms.append((k, m, band(m, EARLY)))
        members[name] = ms
        rows.append((name, text, ms))
    md += ["| mesh | members run | triangles | fine zone + transition (mm) | members with a band | band length, median "
           "(mm) | farthest band joint per member (mm) | its height above the ply's lower face, median (mm) |",
           "|---|---|---|---|---|---|---|---|"]
    for name, text, ms in rows:
        if not ms:
            md.append(f"| {name}: {text} | 0 | - | - | - | - | - | - |")
            continue
        with_band = [(k, b) for k, _, b in ms if b["length"] >= BAND_MIN]
        m0 = ms[0][1]
        later = [m for _, m, _ in ms if m["end"] > EARLY * 1.01]
        by_end = (f" ({later[0]['end'] * 1e3:.2g} ms: {sum(1 for m in later if band(m)['length'] >= BAND_MIN)} of "
                  f"{len(later)})" if later else "")
        md.append(f"| {name}: {text} | {len(ms)} | {m0['all_triangles']} | {fmt_mm(m0['zone'])} + {fmt_mm(m0['width'])} | "
                  f"{len(with_band)} of {len(ms)}{by_end} | "
                  + (f"{np.median([b['length'] for _, b in with_band]) * 1e3:.0f}" if with_band else "-") + " | "
                  + ", ".join(f"{k}: {band_end(b)}" + (f" ({m['end'] * 1e3:.2g} ms: {band_end(band(m))})"
                                                          if m["end"] > EARLY * 1.01 else "") for k, m, b in ms) + " | "
                  + (f"{np.median([b['height'] for _, b in with_band]) * 1e3:.2f}" if with_band else "-") + " |")
    md += [""]
    for name, ms in members.items():
        for k, m, b in ms:
            if k != 3:
                continue
            png = f"zone-edge-{name.replace(' ', '-')}-seed{k}.png"
            figure(m, doc / png, f"FTG-ANG strength seed {k}, {name}: top ply's broken joints by 0.3 ms")
            md += [f"![{png}]({png})", ""]
    md += findings(members)
    (doc / "zone-edge.md").write_text("\n".join(md) + "\n")
    print(f"wrote {doc / 'zone-edge.md'}")
    return 0


def findings(members):
    """What the table shows, in numbers read from it (no sentence without its count)."""
    out = ["## What it shows", ""]
    base = members.get("ensemble", [])
    for name, ms in members.items():
        final = [(m, band(m)) for _, m, _ in ms]
        ends = [b["far"] for m, b in final if b["length"] >= BAND_MIN]
        if ends:
            stops = ", ".join(sorted({f"{m['end'] * 1e3:.2g}" for m, _ in final}))
            out.append(f"- {name}: by each run's end ({stops} ms) "
                       f"the bands end at |x| = {fmt_mm(min(ends))}-{fmt_mm(max(ends))} mm, against the fine zone's edge "
                       f"at {fmt_mm(ms[0][1]['zone'])} mm (the transition to the coarse size spans "
                       f"{fmt_mm(ms[0][1]['width'])} mm beyond it).")
        if name == "ensemble" or not ms or not base:
            continue
        seeds = {k for k, _, _ in ms}
        b0 = [k for k, _, b in base if k in seeds and b["length"] >= BAND_MIN]
        b1 = [k for k, _, b in ms if b["length"] >= BAND_MIN]
        beyond = [k for k, m, _ in ms if (b := band(m))["length"] >= BAND_MIN and b["far"] > 0.15]
        out.append(f"- {name}: of the strength seeds run on both ({len(seeds)}), the ensemble's mesh has a band in "
                   f"{len(b0)} ({', '.join(map(str, b0)) or 'none'}), this mesh in {len(b1)} "
                   f"({', '.join(map(str, b1)) or 'none'})"
                   + (f" by 0.3 ms; by its end, a band beyond the ensemble's zone edge (|x| = 150 mm) in {len(beyond)}"
                      f" ({', '.join(map(str, beyond)) or 'none'})." if ms[0][1]["zone"] > 0.15
                      else "."))
    for mk in ("FTG-ANG-rs", "FTG-FTG-rs"):  # the deterministic runs of the 50 mm zone, to 5 ms
        p = ROOT / "results" / "lg-beam-1mm" / f"{mk}.h5"
        if p.exists():
            m = member(p)
            b = band(m)
            if b["length"] >= BAND_MIN:
                out.append(f"- {mk} with the 50 mm zone (`results/lg-beam-1mm`, to {m['end'] * 1e3:.2g} ms): a band "
                           f"{b['length'] * 1e3:.0f} mm long (both sides of the impact) ending at |x| = "
                           f"{fmt_mm(b['far'])} mm, its farthest joint broken at {b['t_far'] * 1e3:.3f} ms: there the "
                           "arrest lasts to the end.")
    banded = [(m, b) for ms in members.values() for _, m, b in ms if b["length"] >= BAND_MIN]
    if banded:
        iface = [interface_at_end(m["path"]) for m, _ in banded]
        out.append(f"- Under the bands the glass/PVB interface holds: over the {len(banded)} members with a band, the "
                   f"top ply's interface is damaged over {min(d for d, _ in iface) * 1e3:.0f}-"
                   f"{max(d for d, _ in iface) * 1e3:.0f} mm and broken over {min(b for _, b in iface) * 1e3:.0f}-"
                   f"{max(b for _, b in iface) * 1e3:.0f} mm by the end, against bands of "
                   f"{min(b['length'] for _, b in banded) * 1e3:.0f}-{max(b['length'] for _, b in banded) * 1e3:.0f} mm. "
                   "What loads the glass joints there, and why the crack stays about one element above the face, is "
                   "not known from these runs.")
    out += ["", "A different mesh also draws the strengths anew where its joints differ (the zone of 250 mm meshes "
            "the centre anew; mesh_seed moves nodes, which changes each joint's share of the surface), so each "
            "comparison changes both the mesh and, in part, the strengths: what the table can show is whether the "
            "band follows the mesh, not which joint starts it.", ""]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["run", "report"])
    ap.add_argument("--doc", default=str(ROOT / "docs" / "results"))
    a = ap.parse_args()
    return run() if a.what == "run" else report(Path(a.doc))


if __name__ == "__main__":
    sys.exit(main())
