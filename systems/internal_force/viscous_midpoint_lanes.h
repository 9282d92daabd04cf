#pragma once
// viscous_midpoint's W-lane kernel (systems/lanes/kernels.h): triangles first .. first + W - 1
// together on a plain step, the law from the same template on the number type as the
// one-triangle code (viscous_midpoint_law.h). A lane of a lagged material does nothing, a torn
// one is left to the one-triangle code (which integrates its nodes); the forces are added to the
// nodes lane by lane (a triangle's nodes are its own, so no two lanes meet), and the nodes
// integrated. Included only by
// systems/lanes/kernels_w*.cpp.
#include "systems/integrator/central_difference_law.h"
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
    const D vxa = gather<W>(c.vx, na), vya = gather<W>(c.vy, na), fxa = gather<W>(c.fx, na), fya = gather<W>(c.fy, na);
    const D vxb = gather<W>(c.vx, nb), vyb = gather<W>(c.vy, nb), fxb = gather<W>(c.fx, nb), fyb = gather<W>(c.fy, nb);
    const D vxc = gather<W>(c.vx, nc), vyc = gather<W>(c.vy, nc), fxc = gather<W>(c.fx, nc), fyc = gather<W>(c.fy, nc);
    const D rxa = vxa + half * fxa, rya = vya + half * fya;
    const D w00 = vxb + half * fxb - rxa, w01 = vxc + half * fxc - rxa;
    const D w10 = vyb + half * fyb - rya, w11 = vyc + half * fyc - rya;
    const D xa = gather<W>(c.x, na), ya = gather<W>(c.y, na);
    const D xb = gather<W>(c.x, nb), yb = gather<W>(c.y, nb), xc = gather<W>(c.x, nc), yc = gather<W>(c.y, nc);
    const auto m = midpoint_law::force(xb - xa, xc - xa, yb - ya, yc - ya, w00, w01, w10, w11, ks, half);
    const D dis = c.span * m.area * ks * (m.dxx * m.dxx + m.dyy * m.dyy + 2.0 * m.dxy * m.dxy);
    // The nodes' whole forces (viscous_midpoint.cpp's order of operations), then the
    // integrator's update of each (the same template as integrate_node).
    const D Fxb = fxb - m.g00, Fyb = fyb - m.g10, Fxc = fxc - m.g01, Fyc = fyc - m.g11;
    const D Fxa = fxa + (m.g00 + m.g01), Fya = fya + (m.g10 + m.g11);
    const D im = gather<W>(c.inv_mass, na);
    const auto ua = cd::update(Fxa, Fya, im, vxa, vya, xa, ya, c.gx, c.gy, c.dt, c.dt_v);
    const auto ub = cd::update(Fxb, Fyb, im, vxb, vyb, xb, yb, c.gx, c.gy, c.dt, c.dt_v);
    const auto uc = cd::update(Fxc, Fyc, im, vxc, vyc, xc, yc, c.gx, c.gy, c.dt, c.dt_v);
    const D* F[3][2] = {{&Fxa, &Fya}, {&Fxb, &Fyb}, {&Fxc, &Fyc}};
    const cd::UpdateOf<D>* U[3] = {&ua, &ub, &uc};
    for (int l = 0; l < W; ++l) {
      if (!(on >> l & 1)) continue;
      c.damping_dissipated[t + l] += dis[l];
      const uint32_t node[3] = {na[l], nb[l], nc[l]};
      for (int q = 0; q < 3; ++q) {
        const uint32_t k = node[q];
        c.fx[k] = (*F[q][0])[l];
        c.fy[k] = (*F[q][1])[l];
        if (c.constrained[k]) continue;  // left to the supports, as integrate_node leaves it
        c.vx[k] = U[q]->wx[l];
        c.vy[k] = U[q]->wy[l];
        c.x[k] = U[q]->x[l];
        c.y[k] = U[q]->y[l];
      }
    }
  }
  for (; t != end; ++t) rest[left++] = t;
  return left;
}

}  // namespace
}  // namespace shatter
