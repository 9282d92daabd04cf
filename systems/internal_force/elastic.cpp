#include "systems/internal_force/elastic.h"

#include <cmath>

#include "engine/core/parts.h"
#include "systems/internal_force/elastic_law.h"
#include "systems/internal_force/torn.h"
#include "systems/lanes/kernels.h"

namespace shatter {

ElasticConstants prepare_elastic(double young, double poisson, double density, double damping, bool plane_strain) {
  const double mu = young / (2 * (1 + poisson));
  const double lam = young * poisson / ((1 + poisson) * (1 - 2 * poisson));
  // Plane stress: eliminate the thickness strain, lambda* = 2 lambda mu / (lambda + 2 mu).
  return {plane_strain ? lam : 2 * lam * mu / (lam + 2 * mu), mu, 2.0 * damping * std::sqrt(young * density)};
}

namespace {

// One triangle: slot forces, damping work and, on sample steps or where it tears, its stress.
inline void elastic_one(const Model& model, State& state, double dt, bool sample, const double* s0, uint32_t t) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  double* sfx = state.slots.fx.data();
  double* sfy = state.slots.fy.data();
  auto& TS = state.triangles;
  if (skip_torn(state, t, sample)) return;
  const uint32_t a = T.n0[t], b = T.n1[t], c = T.n2[t];
  const uint32_t m = T.material[t];
  const double lambda = M.lambda[m], mu = M.mu[m];
  const double i00 = T.dm00[t], i01 = T.dm01[t], i10 = T.dm10[t], i11 = T.dm11[t];
  const double s0xx = s0 ? s0[t] : 0.0;
  const double A0 = T.area0[t];
  // The law (elastic_law.h, which the lane kernel runs too): strain, stress, nodal forces.
  const auto e = elastic_law::green_strain(x[a], x[b], x[c], y[a], y[b], y[c], i00, i01, i10, i11);
  const auto P = elastic_law::elastic_forces(e, lambda, mu, s0xx, A0, i00, i01, i10, i11);
  double h00 = P.h00, h01 = P.h01, h10 = P.h10, h11 = P.h11;
  const double tr = e.tr, e00 = e.e00, e11 = e.e11, e01 = e.e01;
  // The Cauchy stress is read on sample steps (sensors, frames, the step check) and by
  // the tearing test; other steps skip it.
  const bool cauchy = sample || M.failure_stress[m] > 0;
  double sxx = 0, syy = 0, sxy = 0;
  if (cauchy) {
    const double J = e.f00 * e.f11 - e.f01 * e.f10;
    sxx = (P.p00 * e.f00 + P.p01 * e.f01) / J;
    syy = (P.p10 * e.f10 + P.p11 * e.f11) / J;
    sxy = (P.p00 * e.f10 + P.p01 * e.f11) / J;
  }

  const double ks = T.h[t] * M.viscous_lagged_per_h[m];
  if (ks > 0) {
    const auto v = elastic_law::viscous(e, ks, vx[b] - vx[a], vx[c] - vx[a], vy[b] - vy[a], vy[c] - vy[a], dt);
    h00 -= v.g00;
    h01 -= v.g01;
    h10 -= v.g10;
    h11 -= v.g11;
    sxx += v.v00;
    syy += v.v11;
    sxy += v.v01;
    TS.damping_dissipated[t] += v.dissipated;
  }
  sfx[3 * t + 1] = h00;
  sfy[3 * t + 1] = h10;
  sfx[3 * t + 2] = h01;
  sfy[3 * t + 2] = h11;
  sfx[3 * t] = -(h00 + h01);
  sfy[3 * t] = -(h10 + h11);
  if (cauchy) {
    TS.sxx[t] = sxx;
    TS.syy[t] = syy;
    TS.sxy[t] = sxy;
  }
  if (M.failure_stress[m] > 0) {
    const double c0 = 0.5 * (sxx + syy), r0 = 0.5 * (sxx - syy);
    TS.tearing[t] = c0 + std::sqrt(r0 * r0 + sxy * sxy) >= M.failure_stress[m];
  }
  // Stored energy 1/2 (S0 + C E) : C^-1 : (S0 + C E): an initial stress adds S0 : E and
  // its own energy 1/2 S0 : C^-1 : S0 = S0_xx^2 (lambda + 2 mu) / (8 mu (lambda + mu)).
  if (sample)
    TS.strain_energy[t] = A0 * (0.5 * lambda * tr * tr + mu * (e00 * e00 + e11 * e11 + 2 * e01 * e01) +
                                s0xx * e00 + s0xx * s0xx * (lambda + 2 * mu) / (8 * mu * (lambda + mu)));
}

}  // namespace

void elastic_force(const Model& model, State& state, const StepInfo& step, uint32_t begin, uint32_t end,
                   Lanes lanes, Part part) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  auto& TS = state.triangles;
  const double dt = step.span();  // the interval its work stands for (StepInfo::level)
  const bool sample = step.sample;
  const double* s0 = T.s0xx.empty() ? nullptr : T.s0xx.data();  // residual stress (prestress.h)
  const LaneKernels* kernels = sample ? nullptr : lane_kernels(lanes);
  const ElasticKernel kernel = kernels ? kernels->elastic : nullptr;
  const ElasticColumns k{.n0 = T.n0.data(),
                         .n1 = T.n1.data(),
                         .n2 = T.n2.data(),
                         .material = T.material.data(),
                         .dm00 = T.dm00.data(),
                         .dm01 = T.dm01.data(),
                         .dm10 = T.dm10.data(),
                         .dm11 = T.dm11.data(),
                         .area0 = T.area0.data(),
                         .h = T.h.data(),
                         .lambda = M.lambda.data(),
                         .mu = M.mu.data(),
                         .viscous_per_h = M.viscous_lagged_per_h.data(),
                         .failure_stress = M.failure_stress.data(),
                         .alive = TS.alive.data(),
                         .damping_dissipated = TS.damping_dissipated.data(),
                         .x = state.nodes.x.data(),
                         .y = state.nodes.y.data(),
                         .vx = state.nodes.vx.data(),
                         .vy = state.nodes.vy.data(),
                         .sfx = state.slots.fx.data(),
                         .sfy = state.slots.fy.data(),
                         .s0 = s0,
                         .dt = dt};

  for_part(begin, end, kTriangleGrain, part, [&](uint32_t rb, uint32_t re) {
    if (!kernel) {
      for (uint32_t t = rb; t != re; ++t) elastic_one(model, state, dt, sample, s0, t);
      return;
    }
    // The lane kernel where it can, the triangles it leaves one at a time.
    through_lanes(kernel, k, rb, re, [&](uint32_t t) { elastic_one(model, state, dt, sample, s0, t); });
  });
}

}  // namespace shatter
