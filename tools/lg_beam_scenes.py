#!/usr/bin/python3
"""Writes scenes/lg-beam/<MAKEUP>.toml, the seed's laminated glass beam for every make-up.

The seed (section 3.2, Fig. 6, Tables 1-2) fixes the beam (1 m, 2 x 8 mm glass, 1.52 mm
PVB), the impactor (steel, 40 mm radius head, 5 m/s), the materials and the bond. It gives
no dimensions for the end clamps and no impactor mass; the choices made here (see the
header of each scene) are plausible, documented, and scene values a user can change.

Usage: /usr/bin/python3 tools/lg_beam_scenes.py [OUT_DIR]   (default scenes/lg-beam)
"""
import os
import sys
import textwrap

MAKEUPS = ["ANG-FTG", "FTG-ANG", "HSG-FTG", "FTG-HSG", "HSG-HSG", "FTG-FTG", "ANG-ANG"]
STRENGTH = {"ANG": 45.0e6, "HSG": 70.0e6, "FTG": 150.0e6}  # Table 1, f_t
# With residual stress (<MAKEUP>-rs.toml): every ply has the glass's own strength (ANG's
# 45 MPa) and HSG/FTG get the tempering field sigma(zeta) = sigma_m (1 - 3 zeta^2), surface
# compression 2 sigma_m. HSG: surface compression 25 MPa (sigma_m 12.5 MPa) makes the
# surface strength 45 + 25 = 70 MPa, Table 1's value, inside the usual HSG range of 24-52 MPa
# (EN 1863). FTG: Table 1's 150 MPa would need 105 MPa at the surface and a core tension of
# 52.5 MPa, above the 45 MPa the uniform-strength joints hold at rest; we use sigma_m = 40 MPa
# (surface compression 80 MPa, surface strength 125 MPa), inside the usual FTG range of at
# least 69 MPa (ASTM C1048; EN 12150 plates typically 80-150 MPa).
RS_MID_TENSION = {"ANG": 0.0, "HSG": 12.5e6, "FTG": 40.0e6}
# Strength as a distribution (<MAKEUP>-weibull.toml, for lg-impact --members): the -rs physics,
# and the joints at every glass surface draw their flaw strength from a Weibull weakest link
# (engine/setup/strength.h); the tempering stress adds to it as to the fixed one. Modulus 7:
# the middle of the 5-8 commonly reported for as-received float glass. Scale: EN 572-1 gives
# 45 MPa as the characteristic (5 % fractile) bending strength of annealed float glass; we
# make 45 MPa the 5 % fractile of 0.1 m of surface (the 2D section's most stressed stretch of
# a face, the central 100 mm), scale = 45 MPa / (-ln 0.95)^(1/7) = 68.8 MPa for reference
# 0.1 m. The same flaws for HSG and FTG (tempering does not change the flaws; EN 1863-1's
# 70 MPa and EN 12150-1's 120 MPa characteristic values are the flaw strength plus the surface
# compression).
# A flawless interior, in every glass of the -rs and -weibull scenes (interior = "flawless";
# the -rs scenes mark their surface joints with distribution = "fixed", which draws nothing):
# glass breaks at its surface flaws, so a joint off the surface takes no damage until a crack
# reaches it (one of its triangles' other joints damaged); reached, it holds 45 MPa, the
# cohesive strength cracks run with. Why (docs/results/flawless-interior.md, FTG-FTG-weibull
# at 1 mm to 0.3 ms, members 1-5): with every joint able to start a crack, the FTG bottom ply
# broke first at a core joint 3 mm above its lower face at 0.108 ms in 5 of 5 members, where
# the tempering leaves +32 to +40 MPa against 45 MPa, and the top ply grew a horizontal band
# of 73-134 breaks at |x| >= 10 mm at mid-depth; with the flawless interior the bottom ply
# broke in 1 of 5 (at a drawn surface flaw) and the band did not form.
# Shear strength under pressure, in every glass of every scene: fracture.shear_friction = 0.9
# (the Coulomb term, README "Shear strength under pressure"), the friction of clean glass on glass
# (commonly tabulated as 0.9-1.0). Two reasons, each from runs:
# - Convergence (docs/results/convergence-v1.md, stage A5: ANG-FTG at 1, 0.5 and 0.25 mm to
#   0.3 ms). Without it the top ply's joints under the contact fail by slip under the contact's
#   pressure and the crushing grows without bound under refinement: peak force 206, 289, 850 kN/m,
#   broken length 0.06, 0.145, 1.17 m, 19, 30, 121 fragments. With it: 360, 359, 370 kN/m,
#   0.032, 0.080, 0.157 m, 1, 7, 4 fragments.
# - Weak drawn joints at rest (the -weibull scenes). A drawn surface strength is also the joint's
#   shear strength (by the material's ratio, 1 here), and a slanted joint under a tempered
#   face's compression sigma carries the shear sigma sin(t) cos(t) at rest. Without the term it
#   fails at rest where f_s < sigma / 2, and the run is refused: at a 1 mm fine zone 4 of the
#   first 16 FTG-ANG members were (drawn f_s 22-25 MPa on coarse joints of the FTG ply's faces,
#   whose triangles carry about 59 MPa of the 80 MPa surface compression). With mu the condition
#   is f_s < sigma / 2 (sqrt(1 + mu^2) - mu), 0.45 of that at mu = 0.9: about 13 MPa there,
#   which the weakest of some 2,100 drawn surface joints falls below in about 1 % of the members
#   that fell below 25 MPa ((13/25)^7, the Weibull tail).
SHEAR_FRICTION = 0.9
WEIBULL_MODULUS = 7.0
WEIBULL_REFERENCE = 0.1
WEIBULL_SCALE = 45.0e6 / (-__import__("math").log(0.95)) ** (1.0 / WEIBULL_MODULUS)
WEIBULL_MAKEUPS = ["ANG-FTG", "FTG-ANG", "HSG-FTG", "FTG-HSG", "HSG-HSG", "FTG-FTG"]

# Geometry (m). Bottom ply on y in [0, 8 mm], PVB above it, top (impact-side) ply above that.
L = 1.0
T_GLASS = 0.008
T_PVB = 0.00152
Y_PVB = T_GLASS
Y_TOP = T_GLASS + T_PVB
Y_SURF = 2 * T_GLASS + T_PVB            # 17.52 mm, the impacted face
GRIP = 0.025                            # length of each end held in its channel
T_RUBBER = 0.003                        # rubber strip thickness, above and below the laminate
T_FLANGE = 0.005                        # steel channel flange and web thickness
GAP_END = 0.002                         # gap between the laminate's end and the channel web
FINE_HALF = 0.15                        # fine zone: |x| < 150 mm, the full depth (issue 27). With the
                                        # former 50 mm zone every one of the 60 1 mm ensemble members of
                                        # FTG-ANG, FTG-FTG and HSG-FTG broke joints beyond it by 0.3 ms
                                        # (the farthest at 128 mm), and the -rs runs to 5 ms reached
                                        # 67-121 mm (docs/results/crack-zones.md). The Table 1 scenes'
                                        # late cracks near the clamps (to 419 mm) lie in the coarse mesh.
# The plies whose glass cracks far from the impact by 5 ms have the fine size over the whole beam
# (issue 27: no crack may meet the coarse mesh or a zone boundary), with the PVB between them:
# ANG and HSG plies crack to |x| = 249-443 mm (ANG-FTG's top ply to 5 ms at 1 and 0.5 mm: -332 to
# 431 mm and on the zone's edge at 148-157 mm, runs/convergence-v3/ANG-FTG-h*-midpoint; FTG-ANG's bottom ply to 443 mm in 8 of 20 v8
# members; the Table 1 scenes' HSG plies to 249-386 mm, docs/results/crack-zones.md). FTG plies
# (40 MPa of tempering compression at their faces) keep |x| < FINE_HALF: their -rs runs to 5 ms
# crack to 82-101 mm.
WHOLE_BEAM_GLASS = ("ANG", "HSG")


def fine_half(glass):
    """The fine zone's half-width (m) this generator gives a ply of `glass` ("ANG", "HSG", "FTG")."""
    return L / 2 if glass.upper() in WHOLE_BEAM_GLASS else FINE_HALF


def whole_beam_bodies(makeup):
    """The bodies of a make-up whose fine zone is the whole beam: its ANG and HSG plies and, with
    either, the PVB."""
    top, bottom = makeup.split("-")
    plies = [b for b, g in (("top", top), ("bottom", bottom)) if g in WHOLE_BEAM_GLASS]
    return plies + ["pvb"] if plies else []


TRANSITION = 0.04                       # beyond it the size grows linearly to the coarse size over 40 mm
FINE = 0.0005                           # production fine-zone size (issue: 0.5 mm)
COARSE_GLASS = 0.003
COARSE_PVB = 0.0015
IMPACTOR_W = 0.08
IMPACTOR_H = 0.10                       # total height from the tip
IMPACTOR_R = 0.04
GAP_IMPACT = 5.0e-5                     # initial clearance above the glass (t = 10 us at 5 m/s)
# The force as the drop weight's instrument measures it (issue 29): the section force across
# the impactor at the top of its head, IMPACTOR_R above the tip (the force the head passes to
# the rest of the drop weight: the sum of m (a - g) over the nodes above), raw and through a
# second-order Butterworth low-pass. The seed states no bandwidth; 20 kHz is a choice: it passes
# the beam's oscillation (peaks 0.165 ms apart, 6 kHz, the seed's Fig. 12) and smooths the
# local contact spike of a few microseconds (a 2D line contact's approach closes in about
# 4.4 us). Beside it, the impactor's total contact force against every body it touches.
LOAD_CELL_CUTOFF = 2.0e4


def fine_zone(scene, body="top"):
    """(half-width, transition width) of a body's fine zone in a parsed scene (tomllib) as this
    generator writes it: its first refine box, m (the plies differ since the ANG and HSG ones
    are fine over the whole beam). The tools that read a run's own /meta/scene (crack_zones,
    convergence_report, lg_report) take the zone from here. A body without a refine box has the
    top ply's (as every ply had before the zones differed)."""
    boxes = {b["name"]: b["refine"][0] for b in scene["bodies"] if b.get("refine")}
    box = boxes.get(body, boxes["top"])
    return max(abs(box["min"][0]), abs(box["max"][0])), box.get("transition", 3 * box["size"])


# The plies and the PVB on a new triangulation of Gmsh's nodes, the fine part's nodes moved
# (engine/setup/mesh_delaunay.h, its defaults), since 2026-12-24: Gmsh's Frontal-Delaunay lays
# rows of edges along the faces that the cracks follow (docs/results/band-mode.md), and the
# convergence study v3 (docs/results/convergence-v3.md) ran on this mesh, seeds 1-5.
MESH_KEYS = 'mesh_jitter = "delaunay"\nmesh_seed = 1\n'


def impactor_mass_per_thickness(rho=7850.0):
    import math
    shoulder = IMPACTOR_H - IMPACTOR_R
    return rho * (IMPACTOR_W * shoulder + 0.5 * math.pi * IMPACTOR_R ** 2)


def body(name, material, size, shape, refine=None, velocity=None, extra=""):
    out = ["[[bodies]]", f'name = "{name}"', f'material = "{material}"', f"mesh_size = {size!r}"]
    if velocity:
        out.append(f"velocity = [{velocity[0]!r}, {velocity[1]!r}]")
    out.append(f"shape = {shape}")
    if extra:
        out.append(extra.rstrip("\n"))
    for (x0, y0, x1, y1, s, *t) in refine or []:
        out += ["[[bodies.refine]]", f"min = [{x0!r}, {y0!r}]", f"max = [{x1!r}, {y1!r}]", f"size = {s!r}"]
        out += [f"transition = {t[0]!r}"] if t else []
    return "\n".join(out) + "\n"


def rect(x0, y0, x1, y1):
    return f'{{ type = "rectangle", min = [{x0!r}, {y0!r}], max = [{x1!r}, {y1!r}] }}'


def channel_points(side):
    """A C-shaped steel channel around one end (side = -1 left, +1 right), opening inwards."""
    xe = side * L / 2                       # laminate end
    x_tip = xe - side * GRIP                # flange tips, where the grip ends
    x_web_in = xe + side * GAP_END
    x_web_out = x_web_in + side * T_FLANGE
    y_in0, y_in1 = -T_RUBBER, Y_SURF + T_RUBBER
    y_out0, y_out1 = y_in0 - T_FLANGE, y_in1 + T_FLANGE
    pts = [(x_web_out, y_out0), (x_tip, y_out0), (x_tip, y_in0), (x_web_in, y_in0),
           (x_web_in, y_in1), (x_tip, y_in1), (x_tip, y_out1), (x_web_out, y_out1)]
    if side > 0:
        pts.reverse()                       # keep the polygon counter-clockwise
    return pts


def fine_zone_note(top, bottom, whole):
    """The scene's comment lines on its fine zone and penalties; `whole`: whole_beam_bodies."""
    names = {"top": f"the top ({top}) ply", "pvb": "the PVB", "bottom": f"the bottom ({bottom}) ply"}
    part = [names[b] for b in ("top", "pvb", "bottom") if b not in whole]
    penalties = ("Penalties: contact E, tangential 10 E, fracture 10 E; damping k_s = 2 h sqrt(E rho) (beta = 1) in "
                 "glass, as in the seed.")
    if not whole:  # the words of the scenes before 2026-12-25, so FTG-FTG's text (and its hash) stays as it was
        zone_note = (f"# Fine zone: |x| < {FINE_HALF * 1e3:g} mm over the full depth and the impactor's head, "
                     f"{FINE * 1e3:g} mm\n# (lg-impact --fine SIZE changes every refine size at once). "
                     + penalties.replace("tangential 10 E, ", "tangential\n# 10 E, "))
    else:
        zone = (" and ".join(names[b] for b in ("top", "pvb", "bottom") if b in whole) + " over the whole beam"
                + (f", {' and '.join(part)} at |x| < {FINE_HALF * 1e3:g} mm" if part else "")
                + " and the impactor's head (ANG and HSG plies crack far from the impact by 5 ms; see"
                " tools/lg_beam_scenes.py)")
        zone_note = textwrap.fill(f"Fine zone, {FINE * 1e3:g} mm (lg-impact --fine SIZE changes every refine size at "
                                  f"once): {zone}.", 95, initial_indent="# ", subsequent_indent="# ")
        zone_note += "\n# " + penalties.replace("(beta = 1) in ", "(beta = 1)\n# in ")
    return zone_note


def glass_materials(strength, residual, weibull):
    """The [materials.ang], .hsg and .ftg tables: the tensile strengths `strength`, and with
    residual stress or Weibull strengths their strength tables."""
    return "".join(f"""[materials.{g.lower()}]
density = 2500.0
young = 70.0e9
poisson = 0.2
idealisation = "plane_stress"
damping = 1.0
[materials.{g.lower()}.fracture]
tensile_strength = {strength[g]!r}
fracture_energy = 10.0
shear_friction = {SHEAR_FRICTION!r}
""" + (f"""[materials.{g.lower()}.fracture.strength]
distribution = "weibull"
modulus = {WEIBULL_MODULUS!r}
scale = {round(WEIBULL_SCALE, -3)!r}
flaws = "surface"
reference = {WEIBULL_REFERENCE!r}
seed = 1
interior = "flawless"
""" if weibull else f"""[materials.{g.lower()}.fracture.strength]
distribution = "fixed"
flaws = "surface"
interior = "flawless"
""" if residual else "") + "\n" for g in ("ANG", "HSG", "FTG"))


def scene_notes(residual, weibull):
    """The scene head's lines on drawn strengths and on residual stress."""
    weibull_note = ("# Strength as a distribution: the joints at every glass surface draw a Weibull flaw strength\n"
                    f"# (modulus {WEIBULL_MODULUS:g}, 45 MPa the 5 % fractile of {WEIBULL_REFERENCE:g} m of surface; see tools/lg_beam_scenes.py),\n"
                    "# the tempering stress adds to it; the Coulomb term keeps weak slanted surface joints from\n"
                    "# failing at rest under the tempering compression (see tools/lg_beam_scenes.py);\n"
                    "# run with lg-impact --members N (or shatter ensemble).\n"
                    if weibull else "")
    return weibull_note + ("# With residual (tempering) stress: every ply has the glass's own strength, 45 MPa, and HSG\n"
                           "# and FTG plies carry the field sigma_m (1 - 3 zeta^2) (HSG sigma_m 12.5 MPa, FTG 40 MPa; see\n"
                           "# tools/lg_beam_scenes.py), relaxed to equilibrium before t = 0. Every glass interior is\n"
                           "# flawless (interior = \"flawless\"): only joints at a surface start a crack, and a crack\n"
                           "# reaches the others (see tools/lg_beam_scenes.py).\n" if residual else "")


def scene_bodies(top, bottom, residual, fine_top, fine_pvb, fine_bot, tip_y):
    """The plies, the PVB, the impactor, the rubber strips and the channels."""
    s = ""
    def rs(ply):
        m = RS_MID_TENSION[ply] if residual else 0.0
        return MESH_KEYS + (f"residual_stress = {{ mid_plane_tension = {m!r} }}\n" if m > 0 else "")
    s += body("top", top.lower(), COARSE_GLASS, rect(-L / 2, Y_TOP, L / 2, Y_SURF), fine_top, extra=rs(top)) + "\n"
    s += body("pvb", "pvb", COARSE_PVB, rect(-L / 2, Y_PVB, L / 2, Y_TOP), fine_pvb, extra=MESH_KEYS) + "\n"
    s += body("bottom", bottom.lower(), COARSE_GLASS, rect(-L / 2, 0.0, L / 2, T_GLASS), fine_bot, extra=rs(bottom)) + "\n"
    head = [(-0.012, tip_y, 0.012, tip_y + 0.005, FINE)]
    s += body("impactor", "steel", 0.008,
              f'{{ type = "impactor", tip = [0.0, {tip_y!r}], width = {IMPACTOR_W!r}, '
              f'height = {IMPACTOR_H!r}, radius = {IMPACTOR_R!r} }}', head, velocity=(0.0, -5.0)) + "\n"
    for side, tag in ((-1, "left"), (1, "right")):
        xe = side * L / 2
        x0, x1 = sorted((xe, xe - side * GRIP))
        s += body(f"rubber_{tag}_low", "rubber", 0.0015, rect(x0, -T_RUBBER, x1, 0.0)) + "\n"
        s += body(f"rubber_{tag}_high", "rubber", 0.0015, rect(x0, Y_SURF, x1, Y_SURF + T_RUBBER)) + "\n"
        pts = ", ".join(f"[{x!r}, {y!r}]" for x, y in channel_points(side))
        s += body(f"channel_{tag}", "steel", 0.004, f'{{ type = "polygon", points = [{pts}] }}') + "\n"
    return s


def scene_coupling():
    """The glass/PVB interfaces and the contact pairs."""
    s = ""
    for a, b in (("top", "pvb"), ("pvb", "bottom")):
        s += f"""[[interfaces]]
between = ["{a}", "{b}"]
model = "xu_needleman"
normal_strength = 5.0e6
shear_strength = 2.0e6
g1c = 450.0
g2c = 450.0
plastic_limit_normal = "auto"
plastic_limit_shear = "auto"

"""
    pairs = [("impactor", "top", 0.2), ("top", "top", 0.2), ("bottom", "bottom", 0.2),
             ("top", "pvb", 0.5), ("pvb", "bottom", 0.5), ("impactor", "pvb", 0.5),
             ("impactor", "bottom", 0.2)]
    for tag in ("left", "right"):
        pairs += [(f"rubber_{tag}_low", "bottom", 0.5), (f"rubber_{tag}_high", "top", 0.5),
                  (f"rubber_{tag}_low", f"channel_{tag}", 0.5), (f"rubber_{tag}_high", f"channel_{tag}", 0.5),
                  ("top", f"channel_{tag}", 0.2), ("bottom", f"channel_{tag}", 0.2), ("pvb", f"channel_{tag}", 0.5)]
    s += "[contact]\npairs = [\n"
    s += ",\n".join(f'  {{ between = ["{a}", "{b}"], friction = {f!r} }}' for a, b, f in pairs)
    s += "\n]\n\n"
    return s


def scene_fixtures(tip_y):
    """The channels' supports, the sensors and the probes."""
    s = ""
    for tag, side in (("left", -1), ("right", 1)):
        pts = channel_points(side)
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        x_out = min(xs) if side < 0 else max(xs)
        for (x0, y0, x1, y1) in ((x_out, min(ys), x_out, max(ys)),
                                 (min(xs), min(ys), max(xs), min(ys)),
                                 (min(xs), max(ys), max(xs), max(ys))):
            s += f"""[[supports]]
body = "channel_{tag}"
min = [{x0!r}, {y0!r}]
max = [{x1!r}, {y1!r}]
fix = ["x", "y"]

"""
    for name, x in (("RF1", 0.076), ("RF2", 0.25), ("RF3", 0.46)):
        s += f"""[[sensors]]
name = "{name}"
point = [{x!r}, 0.0]
quantities = ["max_principal_stress", "stress", "acceleration", "velocity"]

"""
    s += f"""[[probes]]
name = "impact"
kind = "contact_force"
between = ["impactor", "top"]

[[probes]]
name = "impactor_total"
kind = "contact_force"
between = ["impactor", "*"]

[[probes]]
name = "load_cell"
kind = "section_force"
body = "impactor"
above = {tip_y + IMPACTOR_R!r}
cutoff = {LOAD_CELL_CUTOFF!r}
"""
    return s


def scene(makeup, residual=False, weibull=False):
    top, bottom = makeup.split("-")
    residual = residual or weibull
    strength = {k: (STRENGTH["ANG"] if residual else v) for k, v in STRENGTH.items()}
    name = makeup + ("-weibull" if weibull else "-rs" if residual else "")
    m = impactor_mass_per_thickness()
    whole = whole_beam_bodies(makeup)
    hw = {b: L / 2 if b in whole else FINE_HALF for b in ("top", "pvb", "bottom")}
    fine_top = [(-hw["top"], Y_TOP, hw["top"], Y_SURF, FINE, TRANSITION)]
    fine_pvb = [(-hw["pvb"], Y_PVB, hw["pvb"], Y_TOP, FINE, TRANSITION)]
    fine_bot = [(-hw["bottom"], 0.0, hw["bottom"], T_GLASS, FINE, TRANSITION)]
    tip_y = Y_SURF + GAP_IMPACT
    zone_note = fine_zone_note(top, bottom, whole)
    rs_note = scene_notes(residual, weibull)
    glass = glass_materials(strength, residual, weibull)
    s = f"""# The seed's laminated glass beam, make-up {makeup} ({top} on the impact side, {bottom} below).
{rs_note}# Written by tools/lg_beam_scenes.py; change the generator, not this file.
#
# Beam: 1 m long, two 8 mm glass plies, a 1.52 mm PVB interlayer (Mooney-Rivlin, plane
# strain, tears at 25 MPa), Xu-Needleman interface joints on both PVB faces (Table 2, plastic
# limits from Eqs 27-28). The seed gives no clamp dimensions; chosen here: each end held over
# {GRIP * 1e3:g} mm between {T_RUBBER * 1e3:g} mm rubber strips (Table 1 rubber) inside a C-shaped steel channel
# ({T_FLANGE * 1e3:g} mm flanges and web, {GAP_END * 1e3:g} mm end gap), the channel's outer faces fixed (held by the
# frame). The rubber is in frictional contact with the glass (mu 0.5) and the channel (0.5).
# Impactor: steel, {IMPACTOR_W * 1e3:g} mm wide, {IMPACTOR_H * 1e3:g} mm tall, 40 mm radius head, 5 m/s, its tip
# {GAP_IMPACT * 1e3:g} mm above the glass at t = 0. The seed gives no mass; this one is
# {m:.1f} kg per metre of thickness (about {m * 0.1:.1f} kg on a 100 mm wide strip), glass-steel friction 0.2.
{zone_note}
# Glass joints in compression: shear strength f_s + 0.9 |sigma| (shear_friction; see
# tools/lg_beam_scenes.py for the runs that chose it).
# Reference points on the bottom face at 76, 250 and 460 mm from the impact line.
# Probes: the impactor's contact force on the top ply (impact) and against every body
# (impactor_total); its section force at the top of its head (load_cell), raw and through a
# {LOAD_CELL_CUTOFF / 1e3:g} kHz low-pass, the force as the drop weight's instrument sees it.
# Time step: 0.8 of the estimate (a rigorous bound: element eigenvalues plus joint and contact
# row sums; every sample step re-checks it against the deformed shapes). The glass damping at
# the central velocity (viscous = "midpoint", since 2026-12-24), whose stable step is the
# undamped one: 1.71 times fewer steps at 0.5 mm, its change to the results inside the spread
# over meshes (docs/results/convergence-v3.md).
# Plies and PVB: mesh_jitter = "delaunay", mesh_seed = 1 (a mesh without Gmsh's rows).
[time]
end = 5.0e-3
dt = "auto"
safety = 0.8
viscous = "midpoint"

[output]
file = "results/lg-beam/{name}.h5"
series_every = 2.5e-7
frames_every = 2.5e-4

{glass}[materials.pvb]
model = "mooney_rivlin"
density = 1100.0
idealisation = "plane_strain"
failure_stress = 25.0e6

[materials.steel]
density = 7850.0
young = 200.0e9
poisson = 0.3
idealisation = "plane_stress"

[materials.rubber]
# Table 1 rubber (E 2.3 MPa, nu 0.45) as a neo-Hookean solid (Mooney-Rivlin with mu2 = 0):
# mu1 = E / (2 (1 + nu)), k1 = E / (3 (1 - 2 nu)). A linear (St Venant-Kirchhoff) rubber
# collapses under the clamp's compression (its nominal stress falls to zero as the stretch
# goes to zero); the neo-Hookean one stiffens.
model = "mooney_rivlin"
density = 1000.0
mu1 = 7.9310345e5
mu2 = 0.0
k1 = 7.6666667e6
idealisation = "plane_stress"
damping = 0.1

"""
    s += scene_bodies(top, bottom, residual, fine_top, fine_pvb, fine_bot, tip_y)
    s += scene_coupling()
    s += scene_fixtures(tip_y)
    return s


def main():
    if len(sys.argv) > 2 or any(a.startswith("-") for a in sys.argv[1:]):
        if sys.argv[1:] in (["-h"], ["--help"]):
            print("usage: lg_beam_scenes.py [OUT_DIR]   (default scenes/lg-beam): writes the beam's scenes")
            return
        sys.exit(f"lg_beam_scenes.py: expected at most one output directory, got {sys.argv[1:]!r}")
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenes", "lg-beam")
    os.makedirs(out, exist_ok=True)
    n = 0
    for mk in MAKEUPS:
        with open(os.path.join(out, mk + ".toml"), "w") as f:
            f.write(scene(mk))
        n += 1
        if mk != "ANG-ANG":
            with open(os.path.join(out, mk + "-rs.toml"), "w") as f:
                f.write(scene(mk, residual=True))
            n += 1
    for mk in WEIBULL_MAKEUPS:
        with open(os.path.join(out, mk + "-weibull.toml"), "w") as f:
            f.write(scene(mk, weibull=True))
        n += 1
    print(f"wrote {n} scenes to {out}; impactor {impactor_mass_per_thickness():.2f} kg/m")


if __name__ == "__main__":
    main()
