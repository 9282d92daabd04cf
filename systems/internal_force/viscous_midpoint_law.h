#pragma once
// The central velocity's viscous force of one triangle (systems/internal_force/viscous_midpoint.h)
// on the number type R (systems/lanes/number.h): midpoint_one (viscous_midpoint.cpp) runs it on
// double, the lane kernel (viscous_midpoint_lanes.h) on W triangles at once, so their forces
// agree by construction.
#include "systems/lanes/number.h"

namespace shatter::midpoint_law {
namespace {

template <class R>
struct MidpointOf {
  R dxx, dyy, dxy;       // D(v^n), 1/s
  R g00, g01, g10, g11;  // A k_s D(v^n) Ds^-T: nodes b (x: g00, y: g10) and c (g01, g11) take minus these
  R area;                // current area A, m^2
};

// d: the current edges Ds = [x_b - x_a, x_c - x_a; y_b - y_a, y_c - y_a]; w: the predicted
// velocities' differences r_b - r_a, r_c - r_a (rows x, y); ks = k_s; half = h / (2 m).
template <class R>
inline MidpointOf<R> force(R d00, R d01, R d10, R d11, R w00, R w01, R w10, R w11, R ks, R half) {
  const R detd = d00 * d11 - d01 * d10;
  const R inv = 1.0 / detd;
  const R j00 = d11 * inv, j01 = -d01 * inv, j10 = -d10 * inv, j11 = d00 * inv;
  // D(r), as elastic_law::viscous takes it: L = W Ds^-1.
  const R r0 = w00 * j00 + w01 * j10, r1 = w10 * j01 + w11 * j11;
  const R r2 = 0.5 * ((w00 * j01 + w01 * j11) + (w10 * j00 + w11 * j10));
  // B B^T from the shape gradients (b: j00, j01; c: j10, j11; a: minus their sum).
  const R ax = j00 + j10, ay = j01 + j11;
  const R sxx = j00 * j00 + j10 * j10 + ax * ax;
  const R syy = j01 * j01 + j11 * j11 + ay * ay;
  const R sxy = j00 * j01 + j10 * j11 + ax * ay;
  // (I + c B B^T) in (D_xx, D_yy, D_xy), c = h A k_s / (2 m): rows (1 + c sxx, 0, c sxy),
  // (0, 1 + c syy, c sxy), (c sxy / 2, c sxy / 2, 1 + c (sxx + syy) / 2). D_xy by its Schur
  // complement (positive: the matrix is I + c B B^T in the sqrt 2 basis, symmetric positive
  // definite), then D_xx and D_yy.
  MidpointOf<R> m;
  m.area = 0.5 * detd;
  const R c = m.area * (half * ks);
  const R a1 = 1.0 + c * sxx, a2 = 1.0 + c * syy, s = c * sxy, a3 = 1.0 + 0.5 * c * (sxx + syy);
  const R i1 = 1.0 / a1, i2 = 1.0 / a2;
  m.dxy = (r2 - 0.5 * s * (r0 * i1 + r1 * i2)) / (a3 - 0.5 * s * s * (i1 + i2));
  m.dxx = (r0 - s * m.dxy) * i1;
  m.dyy = (r1 - s * m.dxy) * i2;
  // The viscous force of that strain rate (elastic_law::viscous's form).
  const R v00 = ks * m.dxx, v11 = ks * m.dyy, v01 = ks * m.dxy;
  m.g00 = m.area * (v00 * j00 + v01 * j01);
  m.g01 = m.area * (v00 * j10 + v01 * j11);
  m.g10 = m.area * (v01 * j00 + v11 * j01);
  m.g11 = m.area * (v01 * j10 + v11 * j11);
  return m;
}

}  // namespace
}  // namespace shatter::midpoint_law
