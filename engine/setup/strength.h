#pragma once
// Drawn joint strengths (materials.NAME.fracture.strength): a Weibull weakest link that does
// not depend on the mesh. Each crack joint of such a material gets a flaw share s_j, and draws
//   f_j = scale (reference / s_j)^(1/m) (-ln U_j)^(1/m),
// so P(joint j survives a normal traction sigma) = exp(-(s_j / reference) (sigma / scale)^m).
//
// "surface": the flaws lie on the body's boundary (its outline in its own mesh, the faces bonded
// to an interlayer included; edges inside a support's box excluded: they are held, not free).
// On a free surface of a 2D body the stress is uniaxial along the surface, so a joint at a
// surface node whose edge makes the angle theta with the surface sees sigma_tt c^2 with
// c = |sin theta|. Each half of a boundary edge (length l/2) goes to the joint at its node most
// nearly normal to the surface (the largest c; the first in joint order on a tie), which takes
// s_j = (l/2) / c_j^(2m): then s_j c_j^(2m) = l/2, and the node survives sigma_tt with
// exp(-(l/2 / reference) (sigma_tt / scale)^m) whatever its joints' number and angles, so the
// body survives a uniform sigma_tt with exp(-(S / reference) (sigma / scale)^m), S its surface,
// on every mesh (tests/strength_test.cpp). The drawn strength is then c^2 times the node's
// strength in sigma_tt: no joint draws far into the Weibull tail because it barely faces the
// surface. (Until 2026-12-24 the half edge was shared among all the node's joints by
// c_j^(2m) / sum_k c_k^(4m), which holds the same sum but gave the slanted joints tiny shares
// and so strengths far above the normal joint's: in FTG-FTG-weibull at 1 mm, seed 1, drawn
// strengths reached 758 MPa against a median 108 MPa, and every joint whose exact energy needed
// more than the step allowed lay 22-49 degrees from the surface; README "Exact fracture
// energy".) The other joints at the node draw nothing and keep the interior's strength.
// "volume": every joint of the body, by the area of its triangles (a triangle's area split
// among its joint edges); orientation is not weighted (a uniform field meets joints of every
// angle in an unstructured mesh; the share is exact only for the joints that face the stress).
//
// U_j comes from a counter-based draw (engine/setup/draw.h) of (seed, material, the joint's rank among its
// material's drawing joints in the joint order): the same bits on any thread count and on
// resume (the world is rebuilt from the same scene). Shear strength follows the material's
// ratio shear_strength / tensile_strength. Other joints keep tensile_strength.
//
// distribution = "fixed" draws nothing: the surface joints (every joint at the surface not
// along it: each half edge shared by c^2 / sum c^4 among them, a mark only) keep
// tensile_strength, and the table only says where the flaws are, for interior = "flawless"
// (the deterministic beam scenes: glass whose interior is reached only by a running crack).
#include <cstdint>
#include <string>

#include "engine/core/world.h"
#include "engine/setup/scene.h"

namespace shatter {

// Fills JointModel::f_t and f_s (the material's strengths, an interface joint its own), and
// for materials with a strength distribution JointModel::flaw_share and the drawn values.
// Needs the joints, triangles and nodes numbered (after build_joints). What it finds wrong
// with the surface is added to `warnings`.
void assign_strengths(const SceneSpec& spec, Model& model, std::vector<std::string>& warnings);

// Where a material's interior is flawless (strength.interior): JointModel::flawless (its crack
// joints without a flaw share) and, for every crack joint, the other crack joints of its two
// triangles (neighbours, those its damage reaches); both empty otherwise. After
// assign_strengths and contact_participants (it reads contact.tri_joints).
void mark_flawless(Model& model);

// "material NAME: N joints draw ... (surface share S m of the body's L m ...)" per drawing material.
std::string strength_summary(const Model& model);

}  // namespace shatter
