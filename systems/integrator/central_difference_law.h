#pragma once
// One free node's central-difference update (systems/integrator/central_difference.h) on the
// number type R (systems/lanes/number.h): integrate_one (central_difference.cpp) runs it on
// double, the lane kernel (central_difference_lanes.h) on W nodes at once.
#include "systems/lanes/number.h"

namespace shatter::cd {
namespace {

template <class R>
struct UpdateOf {
  R ax, ay;  // a^n = f^n / m + g
  R wx, wy;  // v^{n+1/2} = v^{n-1/2} + dt_v a^n
  R x, y;    // x^{n+1} = x^n + dt v^{n+1/2}
};

// f: the node's force, im its inverse mass, u its velocity v^{n-1/2}, (x, y) its position;
// dt the position update's step, dt_v the velocity update's (StepInfo::velocity_dt).
template <class R>
inline UpdateOf<R> update(R fx, R fy, R im, R ux, R uy, R x, R y, double gx, double gy, double dt, double dt_v) {
  UpdateOf<R> u;
  u.ax = fx * im + gx;
  u.ay = fy * im + gy;
  u.wx = ux + dt_v * u.ax;
  u.wy = uy + dt_v * u.ay;
  u.x = x + dt * u.wx;
  u.y = y + dt * u.wy;
  return u;
}

}  // namespace
}  // namespace shatter::cd
