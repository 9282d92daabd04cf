#pragma once
// System `discrete_crack`: Munjiza's discrete crack model on the glass joints
// (physics.md section 3, seed Eqs 21-24 with the softening function's parenthesis fixed).
//
// Reads:  nodes.x/y/vx/vy, joints (Model), crack laws, joints.unreached. Writes: slots of its
//         joints (4 per joint), joints.dmax*, joints.failing, joints.work, joints.stored
//         (sample steps), joints.softening (z(D) kept with its D, where D has grown),
//         joints.onset.
// Parallel shape: parallel_for over its joint range; a joint writes only its own slots and
// columns. Topology is not changed here: `failing` is a candidate bit that the fracture
// update applies serially in id order.
//
// Per joint, opening o and sliding s are taken in the joint's current frame (mean
// direction of its two faces, length h) at the two ends and the midpoint, with Simpson
// weights h/6, 2h/3, h/6 (the midpoint share split equally between the node pairs).
// Damage at a point: both past peak D = sqrt(((o-o_p)/o_t)^2 + ((|s|-s_p)/s_t)^2); only
// opening (o-o_p)/o_t; only sliding (|s|-s_p)/s_t; else 0; capped at 1. The largest damage
// reached is kept per point, so damage never heals: unloading and reloading follow the
// curve scaled by z(D_max), never the undamaged one. The joint fails when two of its three
// points reach D = 1 (Munjiza).
//
// The work done on each joint is accumulated with the trapezoidal rule in the nodes'
// displacements, W += dt/2 (f^n + f^{n+1}) . v^{n+1/2}, which is the term the central
// difference energy identity needs; `stored` is the energy the joint would give back on
// unloading at its present damage, and dissipated fracture energy is work - stored.
//
// With the material's shear_friction mu > 0 (the Coulomb term) a point in compression,
// sigma = 2 o f_t / o_p < 0, has the shear strength f_s + mu |sigma| and the peak slip
// s_p (f_s + mu |sigma|) / f_s; such a scene runs every joint on the one-joint path.
//
// A flawless interior (strength.interior = "flawless"): an unreached joint (JointState::
// unreached, a joint that draws no surface flaw and that no crack has reached) takes no
// damage, and past a peak its traction goes on at the initial stiffness, sigma = f_t (2 o /
// o_p - 1) and tau = sign(s) f_s (2 |s| / s_p - 1), elastic (stored energy the integral of
// the traction). A joint whose damage first grows from zero sets joints.onset; the fracture
// update then marks the other crack joints of its two triangles reached. Before the peaks an
// unreached joint follows the same law as any other, so the lanes take it as they are.
//
// On plain steps W joints go through the lanes of a vector together (systems/lanes/: W = 8,
// 4 or 2, the widest the CPU has) where they are intact, undamaged and before both peaks at
// all three points (the same operations in the same order, so bitwise the same results);
// any other joint takes the one-joint path.
#include <cstdint>
#include <limits>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

namespace crack {

// Munjiza's softening function z(D) (z(0) = 1, z'(0) = 0, z(1) = 0), or the seed's
// printed form.
double softening(double D, double a, double b, double c, SofteningForm form);

// Integral of z over [0, 1] (composite Simpson, 4000 intervals: error far below 1e-10).
double softening_integral(double a, double b, double c, SofteningForm form);

// Peak and softening extents of one joint of reference length h0 and strengths f_t, f_s
// (the joint's own, JointModel::f_t; the three-argument form takes its material's), and its
// penalty: where energy = "exact", the material's penalty raised where needed, so that the
// work before the peak, 2/3 f o_p = 4/3 h0 f^2 / p, is at most pre_peak_share G in either
// mode; the softening then dissipates the rest, so the work to failure is G at every joint.
// (Until 2026-12-24 a drawn strength's raise was capped at the step of the material's own
// strength, and a joint beyond it worked 2/3 f o_p more than G; README "Exact fracture energy".)
struct Extents {
  double o_p, s_p, o_t, s_t;
  double penalty;  // the joint's penalty p, Pa (o_p = 2 h0 f_t / p)
};
Extents extents(const CrackLaws& laws, uint32_t material, double h0, double f_t, double f_s);
Extents extents(const CrackLaws& laws, uint32_t material, double h0);

// The penalty at which the pre-peak work of a joint of length h0 and strength f is the share
// s of its fracture energy g: 4/3 h0 f^2 / (s g).
double exact_penalty(double h0, double f, double g, double share);

// The fracture penalty where a material gives none: 10 E (the seed's choice).
inline double default_penalty(double young) { return 10.0 * young; }

// The opening that holds a normal traction sigma < f_t before the peak (the inverse of the
// law's pre-peak branch sigma = (2 r - r^2) f_t, r = o / o_p, and of its compression
// penalty sigma = 2 o f_t / o_p), and the slip that holds a shear traction |tau| < f_s: what
// a residual stress field starts the joints at (engine/setup/prestress.h).
double held_opening(double sigma, double f_t, double o_p);
double held_slip(double tau, double f_s, double s_p);

}  // namespace crack

void discrete_crack(const Model& model, State& state, const StepInfo& step, Lanes lanes = Lanes::widest, Part part = {});

}  // namespace shatter
