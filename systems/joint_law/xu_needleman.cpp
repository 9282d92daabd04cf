#include "systems/joint_law/xu_needleman.h"

#include <cmath>

#include "engine/core/parts.h"
#include "systems/joint_law/joint_frame.h"

namespace shatter {

namespace xn {

Derived prepare(double f_t, double f_s, double g1, double g2, double compression_penalty, double plastic_normal,
                double plastic_shear) {
  const double e = std::exp(1.0);
  Derived d;
  d.delta_n = g1 / (e * f_t);
  d.delta_s = g2 / (std::sqrt(e) * f_s);
  d.k_n = g1 / (d.delta_n * d.delta_n);
  d.k_t = g2 / (d.delta_s * d.delta_s);
  d.k_c = compression_penalty > 0 ? compression_penalty : g1 / (d.delta_n * d.delta_n);
  d.o_t = 3 * g1 / f_t;
  d.s_t = 3 * g2 / f_s;
  // Eqs 27-28 with the consistent lengths: (peak length + ultimate separation) / 2.
  d.o_pl = plastic_normal > 0 ? plastic_normal : 0.5 * (d.delta_n + d.o_t);
  d.s_pl = plastic_shear > 0 ? plastic_shear : 0.5 * (d.delta_s + d.s_t);
  return d;
}

bool update(const InterfaceLaws& L, uint32_t i, double o, double s, Point& p, double& tn, double& tt) {
  const double dn = L.delta_n[i], ds = L.delta_s[i], Kn = L.k_n[i], Kt = L.k_t[i];
  // The two exponentials of a history value, each taken once per value (the law would
  // otherwise take the same exp(-k_t^2/(2 delta_s^2)) up to four times a step): e is
  // exp(-k/delta_n) or exp(-k^2/(2 delta_s^2)) of the k given.
  auto en = [&](double k) { return std::exp(-k / dn); };
  auto et = [&](double k) { return std::exp(-k * k / (2 * ds * ds)); };
  auto Fn = [&](double k, double e) { return Kn * k * e; };
  auto Ft = [&](double k, double e) { return Kt * k * e; };
  auto pbar_n = [&](double k, double e) { return std::min(k * (1 - e), L.o_pl[i]); };
  auto pbar_t = [&](double k, double e) { return std::min(k * (1 - e), L.s_pl[i]); };
  // Shear first (its coupling factor on the normal traction uses the updated history), with
  // the normal history of the last step for g_n.
  const double en_kn = en(p.kn);
  double et_kt = et(p.kt);
  const double gn = (1 + p.kn / dn) * en_kn;
  const double se = s - p.pt;
  const double kut = p.kt > 0 ? Ft(p.kt, et_kt) / (p.kt - pbar_t(p.kt, et_kt)) : Kt;
  const double trial = kut * se;
  if (std::abs(trial) <= Ft(p.kt, et_kt)) {
    tt = gn * trial;
  } else {
    const double k2 = std::abs(se) + pbar_t(p.kt, et_kt);
    const double et2 = et(k2);
    const double sg = se < 0 ? -1.0 : 1.0;
    p.pt += sg * (pbar_t(k2, et2) - pbar_t(p.kt, et_kt));
    p.kt = k2;
    et_kt = et2;
    tt = sg * gn * Ft(k2, et2);
  }
  // Normal.
  const double gt = et_kt;  // et_kt follows k_t: here of the updated one
  if (o - p.pn <= 0) {
    tn = L.k_c[i] * (o - p.pn);
  } else if (o > p.kn) {
    p.kn = o;
    const double en2 = en(p.kn);
    p.pn = pbar_n(p.kn, en2);
    tn = gt * Fn(p.kn, en2);
  } else {
    const double kun = Fn(p.kn, en_kn) / (p.kn - p.pn);
    tn = gt * kun * (o - p.pn);
  }
  // Failure of the point (persistent: k_n and k_t never decrease): it carries nothing more.
  const double a = p.kn / L.o_t[i], b = p.kt / L.s_t[i];
  if (a * a + b * b >= 1.0) {
    tn = tt = 0.0;
    return true;
  }
  return false;
}

}  // namespace xn

void xu_needleman(const Model& model, State& state, const StepInfo& step, Part part) {
  const auto& J = model.joints;
  const auto& L = model.interfaces;
  auto& JS = state.joints;
  auto& IS = state.iface;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  double* sfx = state.slots.fx.data();
  double* sfy = state.slots.fy.data();
  const uint32_t base = model.joint_slot_base, first = model.xn_begin;
  const double dt = step.span();  // the interval its work stands for (StepInfo::level)
  const bool sample = step.sample;

  for_part(model.xn_begin, model.xn_end, kTriangleGrain, part, [&](uint32_t b, uint32_t e) {
    for (uint32_t j = b; j != e; ++j) {
      const uint32_t s0 = base + 4 * j, k = j - first;
      const uint32_t nd[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
      double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};
      double stored = 0;
      if (!JS.broken[j]) {
        const uint32_t i = J.material[j];
        // Lagrangian weights: tractions per unit reference length of the interface (the glass
        // face, which hardly strains), so G is per unit bonded area however far the PVB face
        // stretches. The frame still follows the faces.
        const joint::Frame F = joint::frame(x, y, nd);
        const double h = J.h0[j], ux = F.ux, uy = F.uy, nx = F.nx, ny = F.ny;
        const double* px = F.px;
        const double* py = F.py;
        double tnx[3], tny[3];
        int failed = 0;
        double wn = 0, ws = 0;
        for (int q = 0; q < 3; ++q) {
          const double o = px[q] * nx + py[q] * ny, s = px[q] * ux + py[q] * uy;
          xn::Point p{IS.kn[q][k], IS.kt[q][k], IS.pn[q][k], IS.pt[q][k]};
          double tn, tt;
          failed += xn::update(L, i, o, s, p, tn, tt);
          IS.kn[q][k] = p.kn;
          IS.kt[q][k] = p.kt;
          IS.pn[q][k] = p.pn;
          IS.pt[q][k] = p.pt;
          const double w = joint::weight(q, h);
          // Work of separation and of sliding (for the mode ratio, seed Eq 31).
          wn += w * tn * (o - IS.o_prev[q][k]);
          ws += w * tt * (s - IS.s_prev[q][k]);
          IS.o_prev[q][k] = o;
          IS.s_prev[q][k] = s;
          // Recoverable energy: unloading is linear to the plastic offsets.
          stored += w * 0.5 * (tn * (o - p.pn) + tt * (s - p.pt));
          tnx[q] = tn * nx + tt * ux;
          tny[q] = tn * ny + tt * uy;
        }
        IS.work_normal[k] += wn;
        IS.work_shear[k] += ws;
        // All three points must have failed, each released at its own failure: every point then
        // dissipates exactly its share (with two of three, as for the glass joints, the last
        // point's remaining work is lost: up to a sixth of G in a peel, where the opening varies
        // along the joint).
        JS.failing[j] = failed >= 3;
        joint::forces(h, tnx, tny, fx, fy);
      }
      JS.work[j] += joint::commit(sfx, sfy, s0, nd, fx, fy, vx, vy, dt);
      if (sample) JS.stored[j] = stored;
    }
  });
}

}  // namespace shatter
