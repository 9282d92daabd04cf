#include "systems/internal_force/mooney_rivlin.h"

#include <array>
#include <cmath>

#include "engine/core/parts.h"
#include "systems/internal_force/torn.h"
#include "systems/sensors/sensors.h"

namespace shatter {

namespace mr {

namespace {

// What sigma33 and the in-plane stress share at thickness stretch l3: Bb = J^(-2/3) B and the
// diagonal of T = c Bb - mu2 Bb^2 with its trace.
struct Diagonal {
  double J2, J, a, b00, b11, b01, b33, i1, c, t00, t11, t33, tr3;
};

inline Diagonal diagonal(const Params& p, const double f[4], double l3) {
  Diagonal d;
  d.J2 = f[0] * f[3] - f[1] * f[2];
  d.J = d.J2 * l3;
  d.a = std::pow(d.J, -2.0 / 3.0);
  d.b00 = f[0] * f[0] + f[1] * f[1], d.b11 = f[2] * f[2] + f[3] * f[3], d.b01 = f[0] * f[2] + f[1] * f[3];
  d.b33 = l3 * l3;
  d.i1 = d.a * (d.b00 + d.b11 + d.b33);
  d.c = p.mu1 + p.mu2 * d.i1;
  const double a = d.a, c = d.c;
  d.t00 = c * a * d.b00 - p.mu2 * a * a * (d.b00 * d.b00 + d.b01 * d.b01);
  d.t11 = c * a * d.b11 - p.mu2 * a * a * (d.b11 * d.b11 + d.b01 * d.b01);
  d.t33 = c * a * d.b33 - p.mu2 * a * a * d.b33 * d.b33;
  d.tr3 = (d.t00 + d.t11 + d.t33) / 3.0;
  return d;
}

// sigma33 from the shared part: the one formula for s33_at and stress_at.
inline double sigma33(const Params& p, const Diagonal& d) { return (d.t33 - d.tr3) / d.J + p.k1 * (d.J - 1.0); }

// stress_at's work, returning the shared part (the root check's slope reads it).
inline Diagonal stress_from(const Params& p, const double f[4], double l3, double s[3], double& s33, double& energy) {
  const Diagonal d = diagonal(p, f, l3);
  const double J = d.J, a = d.a, b00 = d.b00, b11 = d.b11, b01 = d.b01, b33 = d.b33, i1 = d.i1, c = d.c;
  const double trb2 = a * a * (b00 * b00 + b11 * b11 + 2 * b01 * b01 + b33 * b33);
  // T = c Bb - mu2 Bb^2 (components 00, 11, 01, 33), then its deviator.
  const double t01 = c * a * b01 - p.mu2 * a * a * b01 * (b00 + b11);
  const double pv = p.k1 * (J - 1.0);
  s[0] = (d.t00 - d.tr3) / J + pv;
  s[1] = (d.t11 - d.tr3) / J + pv;
  s[2] = t01 / J;
  s33 = sigma33(p, d);
  const double i2 = 0.5 * (i1 * i1 - trb2);
  energy = 0.5 * p.mu1 * (i1 - 3.0) + 0.5 * p.mu2 * (i2 - 3.0) + 0.5 * p.k1 * (J - 1.0) * (J - 1.0);
  return d;
}

// d sigma33 / d l3 at l3 (from the shared part there), and M, a bound on the magnitudes of
// the terms one evaluation of sigma33 sums (its rounding is below 100 eps M, pow's error
// included: about 30 roundings, each at most eps times the terms it combines).
struct Slope {
  double value, terms;
};

inline Slope sigma33_slope(const Params& p, const Diagonal& d, double l3) {
  const double J2 = d.J2, a = d.a, J = d.J, b00 = d.b00, b11 = d.b11, b01 = d.b01, b33 = d.b33, c = d.c;
  const double da = -2.0 / 3.0 * a / l3;  // a = J^(-2/3), J = J2 l3
  const double di1 = da * (b00 + b11 + b33) + 2.0 * a * l3;
  const double dc = p.mu2 * di1;
  const double q0 = b00 * b00 + b01 * b01, q1 = b11 * b11 + b01 * b01, q3 = b33 * b33;
  const double dca = dc * a + c * da;  // d(c a)
  const double dt00 = dca * b00 - 2.0 * p.mu2 * a * da * q0;
  const double dt11 = dca * b11 - 2.0 * p.mu2 * a * da * q1;
  const double dt33 = dca * b33 + 2.0 * c * a * l3 - p.mu2 * (2.0 * a * da * q3 + 4.0 * a * a * b33 * l3);
  const double dtr3 = (dt00 + dt11 + dt33) / 3.0;
  Slope r;
  r.value = (dt33 - dtr3) / J - (d.t33 - d.tr3) * J2 / (J * J) + p.k1 * J2;
  const double cm = std::abs(p.mu1) + std::abs(p.mu2) * d.i1;  // bounds |c| and its terms
  r.terms = (cm * a * (b00 + b11 + b33) + std::abs(p.mu2) * a * a * (q0 + q1 + q3)) / J + std::abs(p.k1) * (J + 1.0);
  return r;
}

// The root check, s33_at(l3 + h) > s33_at(l3 - h), decided without its two evaluations where
// the slope settles it. The exact difference is 2 h slope to within h^3 times the third
// derivative (below 1e-20 M here); each evaluation is within 100 eps M of the exact value; the
// slope's own rounding moves 2 h slope by less than 1e-20 M. So where 2 h slope > 1e-9 M (a
// margin 10^4 times all of them) the two evaluations compare as greater, bit for bit.
// Elsewhere they are taken.
inline bool settled_rising(const Params& p, const Diagonal& d, double l3, double h) {
  const Slope sl = sigma33_slope(p, d, l3);
  return 2.0 * h * sl.value > 1e-9 * sl.terms;
}

inline bool rising(const Params& p, const double f[4], const Diagonal& d, double l3, double h) {
  return settled_rising(p, d, l3, h) || s33_at(p, f, l3 + h) > s33_at(p, f, l3 - h);
}

}  // namespace

double s33_at(const Params& p, const double f[4], double l3) { return sigma33(p, diagonal(p, f, l3)); }

// Stress for a given thickness stretch l3.
void stress_at(const Params& p, const double f[4], double l3, double s[3], double& s33, double& energy) {
  stress_from(p, f, l3, s, s33, energy);
}

double s33_slope(const Params& p, const double f[4], double l3) {
  return sigma33_slope(p, diagonal(p, f, l3), l3).value;
}

bool rise_settled_by_slope(const Params& p, const double f[4], double l3) {
  return settled_rising(p, diagonal(p, f, l3), l3, 1e-7 * l3);
}

void stress(const Params& p, const double f[4], double& stretch3, double s[3], double& s33, double& energy) {
  if (!p.plane_stress) {
    stretch3 = 1.0;
    stress_at(p, f, 1.0, s, s33, energy);
    return;
  }
  // Newton on sigma33(l3) = 0 with a central-difference slope; converges in a few
  // iterations from the last step's value. Tolerance 1e-12 of the moduli.
  double l3 = stretch3 > 0 ? stretch3 : 1.0;
  const double tol = 1e-12 * (std::abs(p.mu1) + std::abs(p.mu2) + p.k1);
  bool converged = false;  // s, s33 and energy then hold the stress at l3, d its shared part
  Diagonal d{};
  for (int it = 0; it < 30; ++it) {
    d = stress_from(p, f, l3, s, s33, energy);
    if (std::abs(s33) < tol) {
      converged = true;
      break;
    }
    const double h = 1e-7 * l3;
    const double slope = (s33_at(p, f, l3 + h) - s33_at(p, f, l3 - h)) / (2 * h);
    double next = l3 - s33 / slope;
    if (!(next > 0.05 * l3)) next = 0.5 * l3;  // keep the thickness positive
    if (!(next < 20 * l3)) next = 2 * l3;
    l3 = next;
  }
  // Accept only the physical root: sigma33 rising through zero. With mu2 < 0 there is a
  // second root at a strongly compressed thickness; if Newton did not converge or landed
  // there, bisect on a bracket around the incompressible thickness 1/sqrt(J2).
  const double h = 1e-7 * l3;
  if (converged && rising(p, f, d, l3, h)) {
    stretch3 = l3;  // the stress of the converged iteration stands
    return;
  }
  const double J2 = f[0] * f[3] - f[1] * f[2];
  const double q0 = 1.0 / std::sqrt(std::max(J2, 1e-12));
  double lo = 0.9 * q0, hi = 1.6 * q0;
  for (int k = 0; k < 20; ++k) {
    if (s33_at(p, f, hi) > 0) break;
    hi *= 1.5;
  }
  for (int k = 0; k < 20; ++k) {
    if (s33_at(p, f, lo) < 0) break;
    lo *= 0.97;
  }
  for (int k = 0; k < 100; ++k) {
    l3 = 0.5 * (lo + hi);
    (s33_at(p, f, l3) > 0 ? hi : lo) = l3;
  }
  stretch3 = l3;
  stress_at(p, f, l3, s, s33, energy);
}

bool strongly_elliptic(const Params& p, const double f[4], double stretch3) {
  // First Piola-Kirchhoff in-plane P = l3 J2 sigma F^-T (per reference area and thickness).
  auto piola = [&](const double g[4], double P[4]) {
    double l3 = stretch3, s[3], s33, e;
    stress(p, g, l3, s, s33, e);
    const double J2 = g[0] * g[3] - g[1] * g[2];
    const double i00 = g[3] / J2, i01 = -g[1] / J2, i10 = -g[2] / J2, i11 = g[0] / J2;  // F^-1
    const double k = l3 * J2;
    // P = k sigma F^-T: P_ij = k sigma_ik (F^-1)_jk
    P[0] = k * (s[0] * i00 + s[2] * i01);
    P[1] = k * (s[0] * i10 + s[2] * i11);
    P[2] = k * (s[2] * i00 + s[1] * i01);
    P[3] = k * (s[2] * i10 + s[1] * i11);
  };
  double A[4][4];  // A[ij][kl] = dP_ij / dF_kl, index ij = 2 i + j
  const double h = 1e-6;
  for (int kl = 0; kl < 4; ++kl) {
    double gp[4] = {f[0], f[1], f[2], f[3]}, gm[4] = {f[0], f[1], f[2], f[3]};
    gp[kl] += h;
    gm[kl] -= h;
    double Pp[4], Pm[4];
    piola(gp, Pp);
    piola(gm, Pm);
    for (int ij = 0; ij < 4; ++ij) A[ij][kl] = (Pp[ij] - Pm[ij]) / (2 * h);
  }
  // The 36 directions over a half turn, computed once (the same values as computing them here).
  static const auto dirs = [] {
    std::array<std::array<double, 2>, 36> d{};
    for (int a = 0; a < 36; ++a) d[a] = {std::cos(M_PI * a / 36.0), std::sin(M_PI * a / 36.0)};
    return d;
  }();
  for (int a = 0; a < 36; ++a) {
    const double* n = dirs[a].data();
    double Q[2][2];
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) {
        double q = 0;
        for (int j = 0; j < 2; ++j)
          for (int l = 0; l < 2; ++l) q += A[2 * i + j][2 * k + l] * n[j] * n[l];
        Q[i][k] = q;
      }
    const double sym = 0.5 * (Q[0][1] + Q[1][0]);
    if (!(Q[0][0] > 0 && Q[0][0] * Q[1][1] - sym * sym > 0)) return false;
  }
  return true;
}

EllipticBounds elliptic_bounds(const Params& p) {
  auto elliptic = [&](double u, double v) {
    const double f[4] = {std::exp(u), 0, 0, std::exp(v)};
    return strongly_elliptic(p, f, p.plane_stress ? std::exp(-0.5 * (u + v)) : 1.0);
  };
  if (!elliptic(0, 0)) return {1.0, 1.0};
  constexpr int kRays = 72;
  constexpr double kStep = 0.02, kReach = 1.3862943611198906;  // ln 4
  double r = kReach;  // the max-norm of the nearest loss found
  for (int k = 0; k < kRays; ++k) {
    const double cu = std::cos(2 * M_PI * k / kRays), cv = std::sin(2 * M_PI * k / kRays);
    const double norm = std::max(std::abs(cu), std::abs(cv));
    double lo = 0, hi = -1;
    for (double s = kStep; s <= kReach / norm + 1e-12; s += kStep) {
      if (!elliptic(s * cu, s * cv)) {
        hi = s;
        break;
      }
      lo = s;
    }
    if (hi < 0) {  // elliptic to the end of the ray
      r = std::min(r, lo * norm);
      continue;
    }
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (elliptic(mid * cu, mid * cv) ? lo : hi) = mid;
    }
    r = std::min(r, lo * norm);
  }
  const double safe = 0.9 * r;
  return {std::exp(-2 * safe), std::exp(2 * safe)};
}

bool within_elliptic_bounds(const double f[4], const EllipticBounds& b) {
  const double J2 = f[0] * f[3] - f[1] * f[2];
  if (!(J2 > 0)) return false;
  const double c00 = f[0] * f[0] + f[2] * f[2], c11 = f[1] * f[1] + f[3] * f[3], c01 = f[0] * f[1] + f[2] * f[3];
  const double half = 0.5 * (c00 - c11);
  const double emax = 0.5 * (c00 + c11) + std::sqrt(half * half + c01 * c01);
  const double emin = J2 * J2 / emax;  // det C / emax, without the cancellation
  return emax <= b.cmax && emin >= b.cmin;
}

}  // namespace mr

void mooney_rivlin(const Model& model, State& state, const StepInfo& step, Part part) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  double* sfx = state.slots.fx.data();
  double* sfy = state.slots.fy.data();
  auto& TS = state.triangles;
  const double dt = step.span();  // the interval its work stands for (StepInfo::level)
  const bool sample = step.sample;

  for_part(model.mr_begin, model.mr_end, kTriangleGrain / 4, part, [&](uint32_t b, uint32_t e) {
    for (uint32_t t = b; t != e; ++t) {
      if (skip_torn(state, t, sample)) continue;
      const uint32_t a = T.n0[t], b = T.n1[t], c = T.n2[t];
      const uint32_t m = T.material[t];
      const mr::Params p{M.mu1[m], M.mu2[m], M.k1[m], M.idealisation[m] == Idealisation::plane_stress};
      const double d00 = x[b] - x[a], d01 = x[c] - x[a];
      const double d10 = y[b] - y[a], d11 = y[c] - y[a];
      const double i00 = T.dm00[t], i01 = T.dm01[t], i10 = T.dm10[t], i11 = T.dm11[t];
      const double f[4] = {d00 * i00 + d01 * i10, d00 * i01 + d01 * i11, d10 * i00 + d11 * i10, d10 * i01 + d11 * i11};
      double s[3], s33, w;
      double l3 = TS.stretch3[t];
      mr::stress(p, f, l3, s, s33, w);
      TS.stretch3[t] = l3;
      const double detd = d00 * d11 - d01 * d10;
      const double j00 = d11 / detd, j01 = -d01 / detd, j10 = -d10 / detd, j11 = d00 / detd;  // Ds^-1
      const double A = 0.5 * detd * l3;  // current area times thickness stretch
      double sxx = s[0], syy = s[1], sxy = s[2];
      const double ks = T.h[t] * M.viscous_lagged_per_h[m];
      if (ks > 0) {
        const double w00 = vx[b] - vx[a], w01 = vx[c] - vx[a];
        const double w10 = vy[b] - vy[a], w11 = vy[c] - vy[a];
        const double D00 = w00 * j00 + w01 * j10, D11 = w10 * j01 + w11 * j11;
        const double D01 = 0.5 * ((w00 * j01 + w01 * j11) + (w10 * j00 + w11 * j10));
        sxx += ks * D00;
        syy += ks * D11;
        sxy += ks * D01;
        TS.damping_dissipated[t] += dt * A * ks * (D00 * D00 + D11 * D11 + 2 * D01 * D01);
      }
      // Forces -A sigma Ds^-T on nodes b, c; node a takes the balance.
      const double h00 = -A * (sxx * j00 + sxy * j01), h01 = -A * (sxx * j10 + sxy * j11);
      const double h10 = -A * (sxy * j00 + syy * j01), h11 = -A * (sxy * j10 + syy * j11);
      sfx[3 * t + 1] = h00;
      sfy[3 * t + 1] = h10;
      sfx[3 * t + 2] = h01;
      sfy[3 * t + 2] = h11;
      sfx[3 * t] = -(h00 + h01);
      sfy[3 * t] = -(h10 + h11);
      TS.sxx[t] = sxx;
      TS.syy[t] = syy;
      TS.sxy[t] = sxy;
      const double fs = M.failure_stress[m];
      if (fs > 0) TS.tearing[t] = std::max(max_principal(s[0], s[1], s[2]), s33) >= fs;
      if (sample) {
        TS.strain_energy[t] = T.area0[t] * w;
        const mr::EllipticBounds eb{M.elliptic_cmin[m], M.elliptic_cmax[m]};
        TS.unstable[t] = !mr::within_elliptic_bounds(f, eb) && !mr::strongly_elliptic(p, f, l3);
      }
    }
  });
}

}  // namespace shatter
