#pragma once
// central_difference's W-lane kernel (systems/lanes/kernels.h): nodes first .. first + W - 1
// together on a plain step, the update from the same template on the number type as the
// one-node code (central_difference_law.h); a constrained node's lane, and one another system
// integrates (IntegrateColumns::skip), keeps its x and v (the same values stored back: the node
// pass owns its nodes, and the supports and that system come after). Included only by
// systems/lanes/kernels_w*.cpp.
#include "systems/integrator/central_difference_law.h"
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t integrate_nodes(const IntegrateColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using M = typename lanes::Vec<W>::M;
  using lanes::load;
  uint32_t k = begin;
  for (; k + W <= end; k += W) {
    M fixed;
    for (int l = 0; l < W; ++l) fixed[l] = c.constrained[k + l] || (c.skip && c.skip[k + l]) ? -1 : 0;
    const D ux = load<W>(c.vx + k), uy = load<W>(c.vy + k);
    const D x = load<W>(c.x + k), y = load<W>(c.y + k);
    const auto u = cd::update(load<W>(c.fx + k), load<W>(c.fy + k), load<W>(c.inv_mass + k), ux, uy, x, y, c.gx, c.gy,
                              c.dt, c.dt_v);
    lanes::store<W>(c.vx + k, fixed ? ux : u.wx);
    lanes::store<W>(c.vy + k, fixed ? uy : u.wy);
    lanes::store<W>(c.x + k, fixed ? x : u.x);
    lanes::store<W>(c.y + k, fixed ? y : u.y);
  }
  uint32_t left = 0;
  for (; k != end; ++k) rest[left++] = k;
  return left;
}

}  // namespace
}  // namespace shatter
