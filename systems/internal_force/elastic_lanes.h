#pragma once
// elastic_force's W-lane kernel (systems/lanes/kernels.h): triangles first .. first + W - 1
// together on a plain step where they are alive and without a tearing stress, so that no
// Cauchy stress is needed: elastic_one (elastic.cpp) with its branches taken that way, the
// law from the same templates on the number type (elastic_law.h), its damping taken where
// k_s > 0 (a select). A lane outside that case writes nothing and is left to elastic_one.
// Included only by systems/lanes/kernels_w*.cpp.
#include "systems/internal_force/elastic_law.h"
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t elastic_plain(const ElasticColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using lanes::gather;
  using lanes::load;
  const D zero = lanes::splat<W>(0.0);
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
    const D i00 = load<W>(c.dm00 + t), i01 = load<W>(c.dm01 + t);
    const D i10 = load<W>(c.dm10 + t), i11 = load<W>(c.dm11 + t);
    const auto e = elastic_law::green_strain(gather<W>(c.x, c.n0 + t), gather<W>(c.x, c.n1 + t),
                                             gather<W>(c.x, c.n2 + t), gather<W>(c.y, c.n0 + t),
                                             gather<W>(c.y, c.n1 + t), gather<W>(c.y, c.n2 + t), i00, i01, i10, i11);
    const D s0xx = c.s0 ? load<W>(c.s0 + t) : zero;
    const auto P = elastic_law::elastic_forces(e, gather<W>(c.lambda, mat), gather<W>(c.mu, mat), s0xx,
                                               load<W>(c.area0 + t), i00, i01, i10, i11);
    D h00 = P.h00, h01 = P.h01, h10 = P.h10, h11 = P.h11;
    // Damping where any lane is damped, taken where its lane is (elastic_one's `ks > 0`).
    D dis = zero;
    if (lanes::bits<W>(damped) & eligible) {
      const D vxa = gather<W>(c.vx, c.n0 + t), vya = gather<W>(c.vy, c.n0 + t);
      const auto v = elastic_law::viscous(e, ks, gather<W>(c.vx, c.n1 + t) - vxa, gather<W>(c.vx, c.n2 + t) - vxa,
                                          gather<W>(c.vy, c.n1 + t) - vya, gather<W>(c.vy, c.n2 + t) - vya, c.dt);
      h00 = damped ? h00 - v.g00 : h00;
      h01 = damped ? h01 - v.g01 : h01;
      h10 = damped ? h10 - v.g10 : h10;
      h11 = damped ? h11 - v.g11 : h11;
      dis = v.dissipated;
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
