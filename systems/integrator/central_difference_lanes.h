#pragma once
// central_difference's W-lane kernel (systems/lanes/kernels.h): nodes first .. first + W - 1
// together on a plain step, each lane doing central_difference_nodes' operations in its
// order; a constrained node's lane keeps its x and v (the same values stored back: the node
// pass owns its nodes, and the supports come after). Included only by
// systems/lanes/kernels_w*.cpp.
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t integrate_nodes(const IntegrateColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using M = typename lanes::Vec<W>::M;
  using lanes::load;
  const D gx = lanes::splat<W>(c.gx), gy = lanes::splat<W>(c.gy), dt = lanes::splat<W>(c.dt),
          dt_v = lanes::splat<W>(c.dt_v);
  uint32_t k = begin;
  for (; k + W <= end; k += W) {
    M fixed;
    for (int l = 0; l < W; ++l) fixed[l] = c.constrained[k + l] ? -1 : 0;
    const D im = load<W>(c.inv_mass + k);
    const D ax = load<W>(c.fx + k) * im + gx, ay = load<W>(c.fy + k) * im + gy;
    const D ux = load<W>(c.vx + k), uy = load<W>(c.vy + k);
    const D wx = ux + dt_v * ax, wy = uy + dt_v * ay;
    const D x = load<W>(c.x + k), y = load<W>(c.y + k);
    lanes::store<W>(c.vx + k, fixed ? ux : wx);
    lanes::store<W>(c.vy + k, fixed ? uy : wy);
    lanes::store<W>(c.x + k, fixed ? x : x + dt * wx);
    lanes::store<W>(c.y + k, fixed ? y : y + dt * wy);
  }
  uint32_t left = 0;
  for (; k != end; ++k) rest[left++] = k;
  return left;
}

}  // namespace
}  // namespace shatter
