#include "systems/supports/supports.h"

namespace shatter {

void apply_supports(const Model& model, State& state, const StepInfo& step) {
  const auto& N = model.nodes;
  const auto& R = model.supports;
  auto& S = state.nodes;
  auto& P = state.sample;
  const double dt = step.dt, dt_v = step.velocity_dt();
  for (std::size_t i = 0; i < R.size(); ++i) {
    const uint32_t k = R.node[i];
    const double ux = S.vx[k], uy = S.vy[k];
    const double fx = ux + dt_v * (S.fx[k] * N.inv_mass[k] + model.gravity_x);
    const double fy = uy + dt_v * (S.fy[k] * N.inv_mass[k] + model.gravity_y);
    double wx = fx, wy = fy;
    for (uint32_t r = R.row_begin[i]; r < R.row_begin[i + 1]; ++r) {
      if (R.fix_x[r]) wx = 0;
      if (R.fix_y[r]) wy = 0;
      if (step.t < R.until[r]) {
        if (R.drive_x[r]) wx = R.vx[r];
        if (R.drive_y[r]) wy = R.vy[r];
      }
    }
    const double m = N.mass[k];
    const double jx = m * (wx - fx), jy = m * (wy - fy);  // constraint impulse
    double& work = state.supports.external_work[i];
    if (step.sample) state.supports.work_at_sample[i] = work + 0.5 * (jx * ux + jy * uy);
    work += 0.5 * (jx * (ux + wx) + jy * (uy + wy));
    if (step.sample) {
      P.x[k] = S.x[k];
      P.y[k] = S.y[k];
      P.vx[k] = 0.5 * (ux + wx);
      P.vy[k] = 0.5 * (uy + wy);
      P.ax[k] = (wx - ux) / dt_v;
      P.ay[k] = (wy - uy) / dt_v;
      P.kinetic[k] = 0.5 * m * (ux * wx + uy * wy);
    }
    S.vx[k] = wx;
    S.vy[k] = wy;
    S.x[k] += dt * wx;
    S.y[k] += dt * wy;
  }
}

}  // namespace shatter
