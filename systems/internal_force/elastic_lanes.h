#pragma once
// elastic_force's W-lane kernel (systems/lanes/kernels.h): triangles first .. first + W - 1
// together on a plain step where they are alive and without a tearing stress, so that no
// Cauchy stress is needed: elastic_one (elastic.cpp) with its branches taken that way, each
// lane doing its operations in its order, its damping taken where k_s > 0 (a select). A lane
// outside that case writes nothing and is left to elastic_one. Included only by systems/lanes/kernels_w*.cpp.
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t elastic_plain(const ElasticColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using lanes::gather;
  using lanes::load;
  const D zero = lanes::splat<W>(0.0), half = lanes::splat<W>(0.5), one = lanes::splat<W>(1.0);
  const D two = lanes::splat<W>(2.0), dt = lanes::splat<W>(c.dt);
  uint32_t left = 0;
  uint32_t t = begin;
  for (; t + W <= end; t += W) {
    const uint32_t* mat = c.material + t;
    const D ks = load<W>(c.h + t) * gather<W>(c.viscous_per_h, mat);
    unsigned alive = 0;
    for (int l = 0; l < W; ++l) alive |= static_cast<unsigned>(c.alive[t + l] != 0) << l;
    const unsigned eligible = alive & lanes::bits<W>(~(gather<W>(c.failure_stress, mat) > zero));
    const auto damped = ks > zero;  // elastic_one's `ks > 0`: the others keep the elastic forces
    if (eligible == 0) {
      for (int l = 0; l < W; ++l) rest[left++] = t + l;
      continue;
    }
    const D xa = gather<W>(c.x, c.n0 + t), xb = gather<W>(c.x, c.n1 + t), xc = gather<W>(c.x, c.n2 + t);
    const D ya = gather<W>(c.y, c.n0 + t), yb = gather<W>(c.y, c.n1 + t), yc = gather<W>(c.y, c.n2 + t);
    const D lambda = gather<W>(c.lambda, mat), mu = gather<W>(c.mu, mat);
    const D d00 = xb - xa, d01 = xc - xa;
    const D d10 = yb - ya, d11 = yc - ya;
    const D i00 = load<W>(c.dm00 + t), i01 = load<W>(c.dm01 + t);
    const D i10 = load<W>(c.dm10 + t), i11 = load<W>(c.dm11 + t);
    const D f00 = d00 * i00 + d01 * i10, f01 = d00 * i01 + d01 * i11;
    const D f10 = d10 * i00 + d11 * i10, f11 = d10 * i01 + d11 * i11;
    const D e00 = half * (f00 * f00 + f10 * f10 - one);
    const D e11 = half * (f01 * f01 + f11 * f11 - one);
    const D e01 = half * (f00 * f01 + f10 * f11);
    const D tr = e00 + e11;
    const D s0xx = c.s0 ? load<W>(c.s0 + t) : zero;
    const D mu2 = two * mu;
    const D s00 = lambda * tr + mu2 * e00 + s0xx, s11 = lambda * tr + mu2 * e11, s01 = mu2 * e01;
    const D p00 = f00 * s00 + f01 * s01, p01 = f00 * s01 + f01 * s11;
    const D p10 = f10 * s00 + f11 * s01, p11 = f10 * s01 + f11 * s11;
    const D mA0 = -load<W>(c.area0 + t);
    D h00 = mA0 * (p00 * i00 + p01 * i01), h01 = mA0 * (p00 * i10 + p01 * i11);
    D h10 = mA0 * (p10 * i00 + p11 * i01), h11 = mA0 * (p10 * i10 + p11 * i11);
    // Damping: L = Vd Ds^-1, sigma_v = k_s sym(L), forces -A sigma_v Ds^-T with A = J A0
    // (computed where any lane is damped, taken where its lane is).
    D dis = zero;
    if (lanes::bits<W>(damped) & eligible) {
      const D detd = d00 * d11 - d01 * d10;
      const D j00 = d11 / detd, j01 = -d01 / detd, j10 = -d10 / detd, j11 = d00 / detd;
      const D vxa = gather<W>(c.vx, c.n0 + t), vya = gather<W>(c.vy, c.n0 + t);
      const D w00 = gather<W>(c.vx, c.n1 + t) - vxa, w01 = gather<W>(c.vx, c.n2 + t) - vxa;
      const D w10 = gather<W>(c.vy, c.n1 + t) - vya, w11 = gather<W>(c.vy, c.n2 + t) - vya;
      const D l00 = w00 * j00 + w01 * j10, l01 = w00 * j01 + w01 * j11;
      const D l10 = w10 * j00 + w11 * j10, l11 = w10 * j01 + w11 * j11;
      const D D00 = l00, D11 = l11, D01 = half * (l01 + l10);
      const D v00 = ks * D00, v11 = ks * D11, v01 = ks * D01;
      const D A = half * detd;
      h00 = damped ? h00 - A * (v00 * j00 + v01 * j01) : h00;
      h01 = damped ? h01 - A * (v00 * j10 + v01 * j11) : h01;
      h10 = damped ? h10 - A * (v01 * j00 + v11 * j01) : h10;
      h11 = damped ? h11 - A * (v01 * j10 + v11 * j11) : h11;
      dis = dt * A * ks * (D00 * D00 + D11 * D11 + two * D01 * D01);
    }
    const D g0x = -(h00 + h01), g0y = -(h10 + h11);
    double* sx = c.sfx + 3 * t;
    double* sy = c.sfy + 3 * t;
    if (eligible == (1u << W) - 1) {  // every lane: whole vectors
      const D VX[3] = {g0x, h00, h01}, VY[3] = {g0y, h10, h11};
      lanes::store_triples<W>(VX, sx);
      lanes::store_triples<W>(VY, sy);
      const D dd = load<W>(c.damping_dissipated + t);  // added to only where damped
      lanes::store<W>(c.damping_dissipated + t, damped ? dd + dis : dd);
      continue;
    }
    for (int l = 0; l < W; ++l) {
      if (!(eligible >> l & 1)) {
        rest[left++] = t + l;
        continue;
      }
      if (damped[l]) c.damping_dissipated[t + l] += dis[l];
      sx[3 * l] = g0x[l];
      sy[3 * l] = g0y[l];
      sx[3 * l + 1] = h00[l];
      sy[3 * l + 1] = h10[l];
      sx[3 * l + 2] = h01[l];
      sy[3 * l + 2] = h11[l];
    }
  }
  for (; t != end; ++t) rest[left++] = t;
  return left;
}

}  // namespace
}  // namespace shatter
