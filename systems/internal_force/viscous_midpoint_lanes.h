#pragma once
// viscous_midpoint's W-lane kernel (systems/lanes/kernels.h): triangles first .. first + W - 1
// together on a plain step, the law from the same template on the number type as the
// one-triangle code (viscous_midpoint_law.h). A lane of a lagged material does nothing, a torn
// one is left to the one-triangle code (which integrates its nodes); the forces are added to the
// nodes lane by lane (a triangle's nodes are its own, so no two lanes meet), and the nodes
// integrated. Included only by
// systems/lanes/kernels_w*.cpp.
#include "systems/internal_force/viscous_midpoint_law.h"
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t midpoint_plain(const MidpointColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using lanes::gather;
  using lanes::load;
  uint32_t t = begin, left = 0;
  for (; t + W <= end; t += W) {
    unsigned on = 0;
    for (int l = 0; l < W; ++l) {
      const bool mid = c.midpoint[c.material[t + l]] != 0;
      on |= static_cast<unsigned>(mid && c.alive[t + l] != 0) << l;
      if (mid && !c.alive[t + l]) rest[left++] = t + l;  // torn: its nodes still to integrate
    }
    if (on == 0) continue;
    const uint32_t *na = c.n0 + t, *nb = c.n1 + t, *nc = c.n2 + t;
    const D ks = load<W>(c.h + t) * gather<W>(c.viscous_per_h, c.material + t);
    const D half = 0.5 * c.dt_v / gather<W>(c.mass, na);
    const D rxa = gather<W>(c.vx, na) + half * gather<W>(c.fx, na), rya = gather<W>(c.vy, na) + half * gather<W>(c.fy, na);
    const D w00 = gather<W>(c.vx, nb) + half * gather<W>(c.fx, nb) - rxa;
    const D w01 = gather<W>(c.vx, nc) + half * gather<W>(c.fx, nc) - rxa;
    const D w10 = gather<W>(c.vy, nb) + half * gather<W>(c.fy, nb) - rya;
    const D w11 = gather<W>(c.vy, nc) + half * gather<W>(c.fy, nc) - rya;
    const D xa = gather<W>(c.x, na), ya = gather<W>(c.y, na);
    const auto m = midpoint_law::force(gather<W>(c.x, nb) - xa, gather<W>(c.x, nc) - xa, gather<W>(c.y, nb) - ya,
                                       gather<W>(c.y, nc) - ya, w00, w01, w10, w11, ks, half);
    const D dis = c.dt * m.area * ks * (m.dxx * m.dxx + m.dyy * m.dyy + 2.0 * m.dxy * m.dxy);
    for (int l = 0; l < W; ++l) {
      if (!(on >> l & 1)) continue;
      const uint32_t a = na[l], b = nb[l], k = nc[l];
      c.fx[b] -= m.g00[l];
      c.fy[b] -= m.g10[l];
      c.fx[k] -= m.g01[l];
      c.fy[k] -= m.g11[l];
      c.fx[a] += m.g00[l] + m.g01[l];
      c.fy[a] += m.g10[l] + m.g11[l];
      c.damping_dissipated[t + l] += dis[l];
      c.integrate(c.env, a);
      c.integrate(c.env, b);
      c.integrate(c.env, k);
    }
  }
  for (; t != end; ++t) rest[left++] = t;
  return left;
}

}  // namespace
}  // namespace shatter
