#include "systems/internal_force/viscous_midpoint.h"

#include "engine/core/parts.h"
#include "systems/integrator/central_difference.h"
#include "systems/internal_force/viscous_midpoint_law.h"
#include "systems/lanes/kernels.h"

namespace shatter {

StrainRate midpoint_strain_rate(double d00, double d01, double d10, double d11, double w00, double w01, double w10,
                                double w11, double ks, double half) {
  const auto m = midpoint_law::force(d00, d01, d10, d11, w00, w01, w10, w11, ks, half);
  return {m.dxx, m.dyy, m.dxy};
}

namespace {

// One triangle: its damping force at the central velocity added to its nodes, the work, and on
// sample steps the viscous stress.
void midpoint_one(const Model& model, State& state, const StepInfo& step, uint32_t t) {
  const auto& T = model.triangles;
  auto& S = state.nodes;
  const uint32_t a = T.n0[t], b = T.n1[t], c = T.n2[t];
  const double ks = T.h[t] * model.materials.viscous_per_h[T.material[t]];
  const double half = 0.5 * step.velocity_dt() / model.nodes.mass[a];  // the triangle's third, the same at b and c
  // r = v^{n-1/2} + h/2 f / m at each node; only differences enter D.
  const double rxa = S.vx[a] + half * S.fx[a], rya = S.vy[a] + half * S.fy[a];
  const double w00 = S.vx[b] + half * S.fx[b] - rxa, w01 = S.vx[c] + half * S.fx[c] - rxa;
  const double w10 = S.vy[b] + half * S.fy[b] - rya, w11 = S.vy[c] + half * S.fy[c] - rya;
  const double xa = S.x[a], ya = S.y[a];
  const auto m =
      midpoint_law::force(S.x[b] - xa, S.x[c] - xa, S.y[b] - ya, S.y[c] - ya, w00, w01, w10, w11, ks, half);
  S.fx[b] -= m.g00;
  S.fy[b] -= m.g10;
  S.fx[c] -= m.g01;
  S.fy[c] -= m.g11;
  S.fx[a] += m.g00 + m.g01;
  S.fy[a] += m.g10 + m.g11;
  auto& TS = state.triangles;
  TS.damping_dissipated[t] += step.span() * m.area * ks * (m.dxx * m.dxx + m.dyy * m.dyy + 2.0 * m.dxy * m.dxy);
  if (step.sample) {
    TS.sxx[t] += ks * m.dxx;
    TS.syy[t] += ks * m.dyy;
    TS.sxy[t] += ks * m.dxy;
  }
  for (const uint32_t k : {a, b, c}) integrate_node(model, state, step, k);
}

}  // namespace

void viscous_midpoint(const Model& model, State& state, const StepInfo& step, Lanes lanes, Part part) {
  const auto& T = model.triangles;
  const auto& mid = model.materials.viscous_midpoint;
  const LaneKernels* kernels = step.sample ? nullptr : lane_kernels(lanes);
  const MidpointColumns k{.n0 = T.n0.data(),
                          .n1 = T.n1.data(),
                          .n2 = T.n2.data(),
                          .material = T.material.data(),
                          .h = T.h.data(),
                          .viscous_per_h = model.materials.viscous_per_h.data(),
                          .midpoint = mid.data(),
                          .alive = state.triangles.alive.data(),
                          .mass = model.nodes.mass.data(),
                          .damping_dissipated = state.triangles.damping_dissipated.data(),
                          .x = state.nodes.x.data(),
                          .y = state.nodes.y.data(),
                          .vx = state.nodes.vx.data(),
                          .vy = state.nodes.vy.data(),
                          .fx = state.nodes.fx.data(),
                          .fy = state.nodes.fy.data(),
                          .dt = step.dt,
                          .dt_v = step.velocity_dt(),
                          .span = step.span(),
                          .inv_mass = model.nodes.inv_mass.data(),
                          .constrained = model.nodes.constrained.data(),
                          .gx = model.gravity_x,
                          .gy = model.gravity_y};
  for_part(model.elastic_begin, model.elastic_end, kTriangleGrain, part, [&](uint32_t rb, uint32_t re) {
    auto one = [&](uint32_t t) {
      if (!mid[T.material[t]]) return;
      if (state.triangles.alive[t]) {
        midpoint_one(model, state, step, t);
        return;
      }
      for (const uint32_t k : {T.n0[t], T.n1[t], T.n2[t]}) integrate_node(model, state, step, k);  // torn: no force
    };
    if (!kernels) {
      for (uint32_t t = rb; t != re; ++t) one(t);
      return;
    }
    through_lanes(kernels->midpoint, k, rb, re, one);
  });
}

}  // namespace shatter
