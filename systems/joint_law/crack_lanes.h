#pragma once
// discrete_crack's W-lane kernel (systems/lanes/kernels.h): joints first .. first + W - 1
// together where they are intact, undamaged and stay before both peaks at all three points
// (most joints, most steps). There z = 1, no damage grows and none fails, so crack_one
// (discrete_crack.cpp) reduces to the frame, the pre-peak tractions, the forces and the
// work, which both take from the same templates on the number type (joint_frame.h,
// crack_law.h): what is written here is only which joints go and how their data moves. A lane
// outside that case writes nothing and is left to crack_one. Included only by
// systems/lanes/kernels_w*.cpp.
#include "systems/joint_law/crack_law.h"
#include "systems/joint_law/joint_frame.h"
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

template <int W>
uint32_t crack_pre_peak(const CrackColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  using D = typename lanes::Vec<W>::D;
  using M = typename lanes::Vec<W>::M;
  using lanes::gather;
  using lanes::load;
  const D zero = lanes::splat<W>(0.0), one = lanes::splat<W>(1.0), half = lanes::splat<W>(0.5);
  uint32_t left = 0;
  uint32_t j = begin;
  for (; j + W <= end; j += W) {
    unsigned eligible = 0;
    for (int l = 0; l < W; ++l) {
      const uint32_t i = j + l;
      const bool e = !c.broken[i] && c.dmax0[i] == 0 && c.dmax1[i] == 0 && c.dmax2[i] == 0;
      eligible |= static_cast<unsigned>(e) << l;
    }
    if (eligible == 0) {
      for (int l = 0; l < W; ++l) rest[left++] = j + l;
      continue;
    }
    const uint32_t* nd[4] = {c.i0 + j, c.i1 + j, c.j0 + j, c.j1 + j};
    D X[4], Y[4], VX[4], VY[4];
    for (int n = 0; n < 4; ++n) {
      X[n] = gather<W>(c.x, nd[n]);
      Y[n] = gather<W>(c.y, nd[n]);
    }
    const joint::FrameOf<D> F = joint::frame_of(X, Y);
    const D op = load<W>(c.o_p + j), sp = load<W>(c.s_p + j);
    const D ft = load<W>(c.f_t + j), fs = load<W>(c.f_s + j);
    const D oi = c.o0 ? load<W>(c.o0 + j) : zero, si = c.si0 ? load<W>(c.si0 + j) : zero;
    const D mu = c.shear_friction ? gather<W>(c.shear_friction, c.material + j) : zero;
    M ok = zero == zero;
    D tnx[3], tny[3];
    for (int q = 0; q < 3; ++q) {
      const D o = F.px[q] * F.nx + F.py[q] * F.ny + oi, s = F.px[q] * F.ux + F.py[q] * F.uy + si;
      const D as = num::magnitude(s);
      // The Coulomb term in compression, as crack_one takes it (the same operations in the same
      // order, selected lane by lane): f_s + mu |sigma|, the peak slip scaled with it. A scene
      // without the term selects f_s and s_p in every lane, so its two divisions are skipped.
      D fs_q = fs, sp_q = sp;
      if (c.shear_friction) {
        const M pressed = (mu > zero) & (o < zero);
        fs_q = pressed ? crack::pressed_shear_strength(o, op, ft, fs, mu) : fs;
        sp_q = pressed ? crack::pressed_peak_slip(sp, fs_q, fs) : sp;
      }
      // damage() is 0 where neither peak is passed (a NaN falls back too).
      ok &= (o <= op) & (as <= sp_q);
      const D sig = crack::normal_before_peak(o, op, ft, one), tau = crack::shear_before_peak(s, as, sp_q, fs_q, one);
      tnx[q] = sig * F.nx + tau * F.ux;
      tny[q] = sig * F.ny + tau * F.uy;
    }
    const unsigned done = lanes::bits<W>(ok) & eligible;
    D FX[4], FY[4];
    joint::forces(half * F.len, tnx, tny, FX, FY);
    // The work from the slots' last forces and the new ones (joint::commit).
    double* sx = c.sfx + c.base + 4 * j;
    double* sy = c.sfy + c.base + 4 * j;
    D GX[4], GY[4];
    lanes::load_quads<W>(sx, GX);
    lanes::load_quads<W>(sy, GY);
    for (int n = 0; n < 4; ++n) {
      VX[n] = gather<W>(c.vx, nd[n]);
      VY[n] = gather<W>(c.vy, nd[n]);
    }
    const D w = joint::work(GX, GY, FX, FY, VX, VY, c.dt);
    if (done == (1u << W) - 1) {  // every lane: whole vectors
      lanes::store_quads<W>(FX, sx);
      lanes::store_quads<W>(FY, sy);
      for (int l = 0; l < W; ++l) c.failing[j + l] = 0;
      lanes::add_to<W>(c.work + j, w);
      continue;
    }
    for (int l = 0; l < W; ++l) {
      if (!(done >> l & 1)) {
        rest[left++] = j + l;
        continue;
      }
      for (int n = 0; n < 4; ++n) {
        sx[4 * l + n] = FX[n][l];
        sy[4 * l + n] = FY[n][l];
      }
      c.failing[j + l] = 0;
      c.work[j + l] += w[l];
    }
  }
  for (; j != end; ++j) rest[left++] = j;
  return left;
}

}  // namespace
}  // namespace shatter
