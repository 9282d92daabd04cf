#pragma once
// The elastic law of one constant-strain triangle (systems/internal_force/elastic.h) on the
// number type R (systems/lanes/number.h): elastic_one (elastic.cpp) runs it on double, the
// lane kernel (elastic_lanes.h) on W triangles at once, so their forces agree by construction.
#include "systems/lanes/number.h"

namespace shatter::elastic_law {
namespace {

// The current edges Ds, F = Ds Dm^-1 and the Green-Lagrange strain E = (F^T F - I) / 2.
template <class R>
struct StrainOf {
  R d00, d01, d10, d11;  // Ds = [x_b - x_a, x_c - x_a]
  R f00, f01, f10, f11;
  R e00, e11, e01, tr;
};

template <class R>
inline StrainOf<R> green_strain(R xa, R xb, R xc, R ya, R yb, R yc, R i00, R i01, R i10, R i11) {
  StrainOf<R> e;
  e.d00 = xb - xa;
  e.d01 = xc - xa;
  e.d10 = yb - ya;
  e.d11 = yc - ya;
  e.f00 = e.d00 * i00 + e.d01 * i10;
  e.f01 = e.d00 * i01 + e.d01 * i11;
  e.f10 = e.d10 * i00 + e.d11 * i10;
  e.f11 = e.d10 * i01 + e.d11 * i11;
  e.e00 = 0.5 * (e.f00 * e.f00 + e.f10 * e.f10 - 1.0);
  e.e11 = 0.5 * (e.f01 * e.f01 + e.f11 * e.f11 - 1.0);
  e.e01 = 0.5 * (e.f00 * e.f01 + e.f10 * e.f11);
  e.tr = e.e00 + e.e11;
  return e;
}

// S = lambda tr(E) I + 2 mu E (+ S0_xx, a residual stress), P = F S and the nodal forces
// H = -A0 P Dm^-T (columns: nodes b and c; node a takes -(h_b + h_c)).
template <class R>
struct ForcesOf {
  R p00, p01, p10, p11;
  R h00, h01, h10, h11;
};

template <class R>
inline ForcesOf<R> elastic_forces(const StrainOf<R>& e, R lambda, R mu, R s0xx, R A0, R i00, R i01, R i10, R i11) {
  const R mu2 = 2.0 * mu;
  const R s00 = lambda * e.tr + mu2 * e.e00 + s0xx, s11 = lambda * e.tr + mu2 * e.e11, s01 = mu2 * e.e01;
  ForcesOf<R> f;
  f.p00 = e.f00 * s00 + e.f01 * s01;
  f.p01 = e.f00 * s01 + e.f01 * s11;
  f.p10 = e.f10 * s00 + e.f11 * s01;
  f.p11 = e.f10 * s01 + e.f11 * s11;
  const R mA0 = -A0;
  f.h00 = mA0 * (f.p00 * i00 + f.p01 * i01);
  f.h01 = mA0 * (f.p00 * i10 + f.p01 * i11);
  f.h10 = mA0 * (f.p10 * i00 + f.p11 * i01);
  f.h11 = mA0 * (f.p10 * i10 + f.p11 * i11);
  return f;
}

// Viscous damping: L = Vd Ds^-1 (w: the velocity differences of nodes b and c against a),
// sigma_v = k_s sym(L); its nodal forces A sigma_v Ds^-T (subtracted from H) with A = J A0,
// and the work it dissipates over a step dt.
template <class R>
struct ViscousOf {
  R v00, v11, v01;       // sigma_v, Pa
  R g00, g01, g10, g11;  // A sigma_v Ds^-T, to subtract from h
  R dissipated;          // dt A k_s D : D, J/m
};

template <class R>
inline ViscousOf<R> viscous(const StrainOf<R>& e, R ks, R w00, R w01, R w10, R w11, double dt) {
  const R detd = e.d00 * e.d11 - e.d01 * e.d10;
  const R j00 = e.d11 / detd, j01 = -e.d01 / detd, j10 = -e.d10 / detd, j11 = e.d00 / detd;
  const R l00 = w00 * j00 + w01 * j10, l01 = w00 * j01 + w01 * j11;
  const R l10 = w10 * j00 + w11 * j10, l11 = w10 * j01 + w11 * j11;
  const R D00 = l00, D11 = l11, D01 = 0.5 * (l01 + l10);
  ViscousOf<R> v;
  v.v00 = ks * D00;
  v.v11 = ks * D11;
  v.v01 = ks * D01;
  const R A = 0.5 * detd;
  v.g00 = A * (v.v00 * j00 + v.v01 * j01);
  v.g01 = A * (v.v00 * j10 + v.v01 * j11);
  v.g10 = A * (v.v01 * j00 + v.v11 * j01);
  v.g11 = A * (v.v01 * j10 + v.v11 * j11);
  v.dissipated = dt * A * ks * (D00 * D00 + D11 * D11 + 2.0 * D01 * D01);
  return v;
}

}  // namespace
}  // namespace shatter::elastic_law
