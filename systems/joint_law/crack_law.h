#pragma once
// The discrete crack law's tractions before the peak (physics.md section 3), on the number type
// R (systems/lanes/number.h): discrete_crack's one-joint code (discrete_crack.cpp) and its lane
// kernel (crack_lanes.h) both take them from here. z is the softening factor z(D) of the point
// (1 where it is undamaged, which is all the lane kernel takes).
#include "systems/lanes/number.h"

namespace shatter::crack {
namespace {

// sigma for an opening o <= o_p: the compression penalty 2 o f_t / o_p, or (2 r - r^2) z f_t
// with r = o / o_p.
template <class R>
inline R normal_before_peak(R o, R o_p, R f_t, R z) {
  // r = o / o_p written inside its side of the select: a double computes only the side taken
  // (no division for a joint in compression), the lanes compute both (and the one r).
  return o < 0.0 ? 2.0 * o * f_t / o_p : (2.0 * (o / o_p) - (o / o_p) * (o / o_p)) * z * f_t;
}

// tau for a slip s with |s| = as <= s_p: sign(s) (2 r - r^2) z f_s with r = as / s_p.
template <class R>
inline R shear_before_peak(R s, R as, R s_p, R f_s, R z) {
  const R r = as / s_p;
  const R sg = s < 0.0 ? num::constant<R>(-1.0) : num::constant<R>(1.0);
  return sg * (2.0 * r - r * r) * z * f_s;
}

// The Coulomb term (discrete_crack.h) at an opening o < 0 (sigma = 2 o f_t / o_p): the shear
// strength f_s + mu |sigma| and the peak slip scaled with it (the initial stiffness kept). The
// one place it is written: crack_one, the lanes and the prestress's held slip take it here.
template <class R>
inline R pressed_shear_strength(R o, R o_p, R f_t, R f_s, R mu) {
  return f_s - mu * 2.0 * o * f_t / o_p;
}
template <class R>
inline R pressed_peak_slip(R s_p, R f_s_pressed, R f_s) {
  return s_p * f_s_pressed / f_s;
}

}  // namespace
}  // namespace shatter::crack
