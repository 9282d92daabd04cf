#pragma once
// System `xu_needleman`: the glass/PVB interface law, the improved Xu-Needleman law of van
// den Bosch, Schreurs and Geers (2006) in damage form with plastic unloading (seed Eqs 9-20,
// 25-28, corrected as in physics.md section 4).
//
// Reads:  nodes.x/y/vx/vy, joints in the Xu-Needleman range, interface laws.
// Writes: slots of its joints, interface state (history maxima, plastic offsets, work of
//         separation and of sliding), joints.failing/work/stored.
// Parallel shape: parallel_for over its joint range; a joint writes only its own slots and
// state. Failure is a candidate bit for the fracture update, as for the glass joints.
//
// Per integration point (the two ends and the midpoint, Simpson weights as for the crack
// joints), with o the opening and s the slip in the joint's current frame:
//   normal: o - p_n <= 0: T_n = K_c (o - p_n) (no damage in compression);
//           o > k_n (loading): k_n = o, p_n = pbar_n(k_n), T_n = g_t F_n(k_n);
//           else (elastic unloading/reloading): T_n = g_t K_un(k_n) (o - p_n);
//   shear:  s_e = s - p_t, T* = K_ut(k_t) s_e; |T*| <= F_t(k_t): T_t = g_n T*; else the slip
//           grows: k' = |s_e| + pbar_t(k_t), p_t += sign(s_e)(pbar_t(k') - pbar_t(k_t)),
//           k_t = k', T_t = sign(s_e) g_n F_t(k') (under reversal k_t keeps accumulating);
//   F_n(k) = K_n k exp(-k/delta_n), F_t(k) = K_t k exp(-k^2/(2 delta_s^2)),
//   pbar(k) = min(k (1 - F(k)/(K k)), limit), K_un(k) = F(k)/(k - pbar(k)),
//   g_t = exp(-k_t^2/(2 delta_s^2)) (on T_n when opening), g_n = (1 + k_n/delta_n) exp(-k_n/delta_n);
//   failure at (k_n/o_t)^2 + (k_t/s_t)^2 >= 1: the point carries nothing from then on. The
//   joint fails (is retired, its faces left to contact) when all three points have.
#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void xu_needleman(const Model& model, State& state, const StepInfo& step, Part part = {});

namespace xn {

struct Point {
  double kn = 0, kt = 0, pn = 0, pt = 0;
};

// One integration point's update: tractions for opening o and slip s, state advanced in place.
// Returns true when the point has failed.
bool update(const InterfaceLaws& L, uint32_t i, double o, double s, Point& p, double& tn, double& tt);

// The law's derived constants of one interface (InterfaceLaws' columns), from its strengths,
// fracture energies and the optional compression penalty and plastic limits (0: derived):
// the consistent characteristic lengths of physics.md section 4, the initial stiffnesses
// G / delta^2, the ultimate separations 3 G / f and Eqs 27-28's plastic limits.
struct Derived {
  double delta_n, delta_s, k_n, k_t, k_c, o_t, s_t, o_pl, s_pl;
};
Derived prepare(double f_t, double f_s, double g1, double g2, double compression_penalty, double plastic_normal,
                double plastic_shear);

}  // namespace xn

}  // namespace shatter
