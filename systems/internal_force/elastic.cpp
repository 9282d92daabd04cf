#include "systems/internal_force/elastic.h"

#include <cmath>

#include "engine/core/parts.h"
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
  // Current edge matrix Ds and F = Ds Dm^-1.
  const double d00 = x[b] - x[a], d01 = x[c] - x[a];
  const double d10 = y[b] - y[a], d11 = y[c] - y[a];
  const double i00 = T.dm00[t], i01 = T.dm01[t], i10 = T.dm10[t], i11 = T.dm11[t];
  const double f00 = d00 * i00 + d01 * i10, f01 = d00 * i01 + d01 * i11;
  const double f10 = d10 * i00 + d11 * i10, f11 = d10 * i01 + d11 * i11;
  // Green-Lagrange strain and second Piola-Kirchhoff stress.
  const double e00 = 0.5 * (f00 * f00 + f10 * f10 - 1.0);
  const double e11 = 0.5 * (f01 * f01 + f11 * f11 - 1.0);
  const double e01 = 0.5 * (f00 * f01 + f10 * f11);
  const double tr = e00 + e11;
  const double s0xx = s0 ? s0[t] : 0.0;
  const double s00 = lambda * tr + 2 * mu * e00 + s0xx, s11 = lambda * tr + 2 * mu * e11, s01 = 2 * mu * e01;
  // First Piola-Kirchhoff P = F S; nodal forces H = -A0 P Dm^-T (columns: nodes b, c).
  const double p00 = f00 * s00 + f01 * s01, p01 = f00 * s01 + f01 * s11;
  const double p10 = f10 * s00 + f11 * s01, p11 = f10 * s01 + f11 * s11;
  const double A0 = T.area0[t];
  double h00 = -A0 * (p00 * i00 + p01 * i01), h01 = -A0 * (p00 * i10 + p01 * i11);
  double h10 = -A0 * (p10 * i00 + p11 * i01), h11 = -A0 * (p10 * i10 + p11 * i11);
  // The Cauchy stress is read on sample steps (sensors, frames, the step check) and by
  // the tearing test; other steps skip it.
  const bool cauchy = sample || M.failure_stress[m] > 0;
  double sxx = 0, syy = 0, sxy = 0;
  if (cauchy) {
    const double J = f00 * f11 - f01 * f10;
    sxx = (p00 * f00 + p01 * f01) / J;
    syy = (p10 * f10 + p11 * f11) / J;
    sxy = (p00 * f10 + p01 * f11) / J;
  }

  const double ks = T.h[t] * M.viscous_per_h[m];
  if (ks > 0) {
    // L = Vd Ds^-1, sigma_v = k_s sym(L), forces -A sigma_v Ds^-T with A = J A0.
    const double detd = d00 * d11 - d01 * d10;
    const double j00 = d11 / detd, j01 = -d01 / detd, j10 = -d10 / detd, j11 = d00 / detd;
    const double w00 = vx[b] - vx[a], w01 = vx[c] - vx[a];
    const double w10 = vy[b] - vy[a], w11 = vy[c] - vy[a];
    const double l00 = w00 * j00 + w01 * j10, l01 = w00 * j01 + w01 * j11;
    const double l10 = w10 * j00 + w11 * j10, l11 = w10 * j01 + w11 * j11;
    const double D00 = l00, D11 = l11, D01 = 0.5 * (l01 + l10);
    const double v00 = ks * D00, v11 = ks * D11, v01 = ks * D01;
    const double A = 0.5 * detd;
    h00 -= A * (v00 * j00 + v01 * j01);
    h01 -= A * (v00 * j10 + v01 * j11);
    h10 -= A * (v01 * j00 + v11 * j01);
    h11 -= A * (v01 * j10 + v11 * j11);
    sxx += v00;
    syy += v11;
    sxy += v01;
    TS.damping_dissipated[t] += dt * A * ks * (D00 * D00 + D11 * D11 + 2 * D01 * D01);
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
  const double dt = step.dt;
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
                         .viscous_per_h = M.viscous_per_h.data(),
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
