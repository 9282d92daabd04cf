#include "systems/internal_force/elastic.h"

#include <cmath>

#include "engine/parts.h"
#include "systems/internal_force/torn.h"
#include "systems/two_lanes.h"

namespace shatter {

#if defined(__SSE2__)
namespace {

// Triangles t and t + 1 together, two lanes of SSE2, on a plain step (no sample) where both
// are alive, damped (k_s > 0) and without a tearing stress, so that no Cauchy stress is
// needed: the loop body below with its branches taken that way. Each lane does the loop
// body's operations in its order (no contraction: -ffp-contract=off), so the results are
// bitwise the same. Returns false, having written nothing, where either triangle is outside
// that case; the loop body then takes it.
inline bool damped_pair(const Model& model, State& state, double dt, const double* s0, uint32_t t) {
  using two_lanes::load;
  const auto& T = model.triangles;
  const auto& M = model.materials;
  auto& TS = state.triangles;
  const uint32_t u = t + 1;
  if (!(TS.alive[t] & TS.alive[u])) return false;
  const uint32_t mat_t = T.material[t], mat_u = T.material[u];
  if (M.failure_stress[mat_t] > 0 || M.failure_stress[mat_u] > 0) return false;
  const double kt = T.h[t] * M.viscous_per_h[mat_t], ku = T.h[u] * M.viscous_per_h[mat_u];
  if (!(kt > 0) || !(ku > 0)) return false;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  const uint32_t a0 = T.n0[t], b0 = T.n1[t], c0 = T.n2[t];
  const uint32_t a1 = T.n0[u], b1 = T.n1[u], c1 = T.n2[u];
  const __m128d xa = load(x, a0, a1), xb = load(x, b0, b1), xc = load(x, c0, c1);
  const __m128d ya = load(y, a0, a1), yb = load(y, b0, b1), yc = load(y, c0, c1);
  const __m128d lambda = _mm_set_pd(M.lambda[mat_u], M.lambda[mat_t]), mu = _mm_set_pd(M.mu[mat_u], M.mu[mat_t]);
  const __m128d half = _mm_set1_pd(0.5), one = _mm_set1_pd(1.0), two = _mm_set1_pd(2.0);
  const __m128d d00 = xb - xa, d01 = xc - xa;
  const __m128d d10 = yb - ya, d11 = yc - ya;
  const __m128d i00 = load(T.dm00.data(), t, u), i01 = load(T.dm01.data(), t, u);
  const __m128d i10 = load(T.dm10.data(), t, u), i11 = load(T.dm11.data(), t, u);
  const __m128d f00 = d00 * i00 + d01 * i10, f01 = d00 * i01 + d01 * i11;
  const __m128d f10 = d10 * i00 + d11 * i10, f11 = d10 * i01 + d11 * i11;
  const __m128d e00 = half * (f00 * f00 + f10 * f10 - one);
  const __m128d e11 = half * (f01 * f01 + f11 * f11 - one);
  const __m128d e01 = half * (f00 * f01 + f10 * f11);
  const __m128d tr = e00 + e11;
  const __m128d s0xx = s0 ? load(s0, t, u) : _mm_setzero_pd();
  const __m128d mu2 = two * mu;
  const __m128d s00 = lambda * tr + mu2 * e00 + s0xx, s11 = lambda * tr + mu2 * e11, s01 = mu2 * e01;
  const __m128d p00 = f00 * s00 + f01 * s01, p01 = f00 * s01 + f01 * s11;
  const __m128d p10 = f10 * s00 + f11 * s01, p11 = f10 * s01 + f11 * s11;
  const __m128d mA0 = -load(T.area0.data(), t, u);
  __m128d h00 = mA0 * (p00 * i00 + p01 * i01), h01 = mA0 * (p00 * i10 + p01 * i11);
  __m128d h10 = mA0 * (p10 * i00 + p11 * i01), h11 = mA0 * (p10 * i10 + p11 * i11);
  // Damping: L = Vd Ds^-1, sigma_v = k_s sym(L), forces -A sigma_v Ds^-T with A = J A0.
  const __m128d ks = _mm_set_pd(ku, kt);
  const __m128d detd = d00 * d11 - d01 * d10;
  const __m128d j00 = d11 / detd, j01 = -d01 / detd, j10 = -d10 / detd, j11 = d00 / detd;
  const __m128d vxa = load(vx, a0, a1), vya = load(vy, a0, a1);
  const __m128d w00 = load(vx, b0, b1) - vxa, w01 = load(vx, c0, c1) - vxa;
  const __m128d w10 = load(vy, b0, b1) - vya, w11 = load(vy, c0, c1) - vya;
  const __m128d l00 = w00 * j00 + w01 * j10, l01 = w00 * j01 + w01 * j11;
  const __m128d l10 = w10 * j00 + w11 * j10, l11 = w10 * j01 + w11 * j11;
  const __m128d D00 = l00, D11 = l11, D01 = half * (l01 + l10);
  const __m128d v00 = ks * D00, v11 = ks * D11, v01 = ks * D01;
  const __m128d A = half * detd;
  h00 = h00 - A * (v00 * j00 + v01 * j01);
  h01 = h01 - A * (v00 * j10 + v01 * j11);
  h10 = h10 - A * (v01 * j00 + v11 * j01);
  h11 = h11 - A * (v01 * j10 + v11 * j11);
  const __m128d dis = _mm_set1_pd(dt) * A * ks * (D00 * D00 + D11 * D11 + two * D01 * D01);
  TS.damping_dissipated[t] += _mm_cvtsd_f64(dis);
  TS.damping_dissipated[u] += _mm_cvtsd_f64(_mm_unpackhi_pd(dis, dis));
  const __m128d g0x = -(h00 + h01), g0y = -(h10 + h11);
  double* sfx = state.slots.fx.data() + 3 * t;
  double* sfy = state.slots.fy.data() + 3 * t;
  _mm_storel_pd(sfx + 1, h00);
  _mm_storel_pd(sfy + 1, h10);
  _mm_storel_pd(sfx + 2, h01);
  _mm_storel_pd(sfy + 2, h11);
  _mm_storel_pd(sfx, g0x);
  _mm_storel_pd(sfy, g0y);
  _mm_storeh_pd(sfx + 4, h00);
  _mm_storeh_pd(sfy + 4, h10);
  _mm_storeh_pd(sfx + 5, h01);
  _mm_storeh_pd(sfy + 5, h11);
  _mm_storeh_pd(sfx + 3, g0x);
  _mm_storeh_pd(sfy + 3, g0y);
  return true;
}

}  // namespace
#endif

void elastic_force(const Model& model, State& state, const StepInfo& step, uint32_t begin, uint32_t end,
                   Lanes lanes, Part part) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  double* sfx = state.slots.fx.data();
  double* sfy = state.slots.fy.data();
  auto& TS = state.triangles;
  const double dt = step.dt;
  const bool sample = step.sample;
  const bool pairs = lanes == Lanes::two && !sample;
  const double* s0 = T.s0xx.empty() ? nullptr : T.s0xx.data();  // residual stress (prestress.h)

  for_part(begin, end, kTriangleGrain, part, [&](uint32_t rb, uint32_t re) {
    for (uint32_t t = rb; t != re; ++t) {
#if defined(__SSE2__)
      if (pairs && t + 1 != re && damped_pair(model, state, dt, s0, t)) {
        ++t;  // t + 1 done too
        continue;
      }
#endif
      if (skip_torn(state, t, sample)) continue;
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
  });
}

}  // namespace shatter
