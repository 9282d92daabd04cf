#include "systems/joint_law/discrete_crack.h"

#include <algorithm>
#include <cmath>

#include "engine/core/parts.h"
#include "systems/joint_law/crack_law.h"
#include "systems/joint_law/joint_frame.h"
#include "systems/lanes/kernels.h"

namespace shatter {

namespace crack {

double softening(double D, double a, double b, double c, SofteningForm form) {
  const double ab = a + b;
  const double k = form == SofteningForm::munjiza ? (a + c * b) / (ab * (1 - ab)) : a + c * b / (ab * (1 - ab));
  const double u = 1.0 - D;
  return (1.0 - (ab - 1.0) / ab * std::exp(D * k)) * (a * u + b * std::pow(u, c));
}

double softening_integral(double a, double b, double c, SofteningForm form) {
  const int n = 4000;
  double sum = softening(0, a, b, c, form) + softening(1, a, b, c, form);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * softening(static_cast<double>(i) / n, a, b, c, form);
  return sum / (3.0 * n);
}

double exact_penalty(double h0, double f, double g, double share) { return 4.0 / 3.0 * h0 * f * f / (share * g); }

Extents extents(const CrackLaws& L, uint32_t m, double h0, double f_t, double f_s) {
  Extents e;
  e.penalty = L.penalty[m];
  if (L.energy_exact[m]) {
    // The pre-peak work 2/3 f o_p = 4/3 h0 f^2 / p is at most the share s of G in both modes:
    // the joint's penalty is raised where its material's is lower.
    const double s = L.pre_peak_share[m];
    e.penalty = std::max({e.penalty, exact_penalty(h0, f_t, L.g1[m], s), exact_penalty(h0, f_s, L.g2[m], s)});
  }
  e.o_p = 2.0 * h0 * f_t / e.penalty;
  e.s_p = 2.0 * h0 * f_s / e.penalty;
  if (L.energy_exact[m]) {
    // Mode I work to failure: f_t (2/3 o_p + o_t I_z) = G_I (physics.md section 3); the rest
    // after the peak, at least (1 - s) G, is positive because s < 1 (scene.cpp refuses others).
    e.o_t = (L.g1[m] - 2.0 / 3.0 * f_t * e.o_p) / (f_t * L.iz[m]);
    e.s_t = (L.g2[m] - 2.0 / 3.0 * f_s * e.s_p) / (f_s * L.iz[m]);
  } else {
    e.o_t = 3.0 * L.g1[m] / f_t;
    e.s_t = 3.0 * L.g2[m] / f_s;
  }
  return e;
}

Extents extents(const CrackLaws& L, uint32_t m, double h0) { return extents(L, m, h0, L.f_t[m], L.f_s[m]); }

double held_opening(double sig, double f_t, double o_p) {
  return sig >= 0 ? (1.0 - std::sqrt(1.0 - sig / f_t)) * o_p : sig * o_p / (2.0 * f_t);
}

double held_slip(double tau, double f_s, double s_p) {
  const double r = 1.0 - std::sqrt(1.0 - std::abs(tau) / f_s);
  return (tau < 0 ? -r : r) * s_p;
}

}  // namespace crack

namespace {

struct Law {
  double f_t, f_s, o_p, s_p, o_t, s_t, a, b, c;
  SofteningForm form;
};

// Damage of one point from its opening and sliding.
inline double damage(const Law& L, double o, double s) {
  const double as = std::abs(s);
  const bool po = o > L.o_p, ps = as > L.s_p;
  double D = 0;
  if (po && ps) {
    const double u = (o - L.o_p) / L.o_t, v = (as - L.s_p) / L.s_t;
    D = std::sqrt(u * u + v * v);
  } else if (po) {
    D = (o - L.o_p) / L.o_t;
  } else if (ps) {
    D = (as - L.s_p) / L.s_t;
  }
  return std::min(D, 1.0);
}

// Tractions (normal sigma, shear tau) at one point with damage factor z, and (kEnergy: on
// sample steps only) its recoverable energy density psi (J/m^2) at that damage. Before the
// peaks the law of crack_law.h, which the lane kernel runs too. An unreached joint of a
// flawless interior (z = 1) goes on past a peak at the initial stiffness, sigma = f_t (2 r - 1)
// with r = o / o_p (continuous at the peak, slope 2 f_t / o_p = p / h0) and elastic: psi =
// 2/3 f_t o_p + f_t o (o - o_p) / o_p, the integral of sigma from 0; the shear alike.
template <bool kEnergy>
inline void traction(const Law& L, double o, double s, double z, bool unreached, double& sigma, double& tau,
                     double& psi) {
  if (o <= L.o_p) {
    sigma = crack::normal_before_peak(o, L.o_p, L.f_t, z);
    if (kEnergy) {
      const double r = o / L.o_p;
      psi = o < 0 ? L.f_t * o * o / L.o_p : z * L.f_t * L.o_p * (r * r - r * r * r / 3.0);
    }
  } else if (unreached) {
    sigma = L.f_t * (2.0 * (o / L.o_p) - 1.0);
    if (kEnergy) psi = L.f_t * (2.0 / 3.0 * L.o_p + o * (o - L.o_p) / L.o_p);
  } else {
    sigma = z * L.f_t;
    if (kEnergy) psi = z * L.f_t * (2.0 / 3.0 * L.o_p + (o - L.o_p));
  }
  const double as = std::abs(s);
  if (as <= L.s_p) {
    tau = crack::shear_before_peak(s, as, L.s_p, L.f_s, z);
    if (kEnergy) {
      const double r = as / L.s_p;
      psi += z * L.f_s * L.s_p * (r * r - r * r * r / 3.0);
    }
  } else if (unreached) {
    tau = (s < 0 ? -1.0 : 1.0) * L.f_s * (2.0 * (as / L.s_p) - 1.0);
    if (kEnergy) psi += L.f_s * (2.0 / 3.0 * L.s_p + as * (as - L.s_p) / L.s_p);
  } else {
    tau = (s < 0 ? -1.0 : 1.0) * z * L.f_s;
    if (kEnergy) psi += z * L.f_s * (2.0 / 3.0 * L.s_p + (as - L.s_p));
  }
}

}  // namespace

namespace {

// What a range of joints reads and writes.
struct Columns {
  const JointModel& J;
  const CrackLaws& C;
  JointState& JS;
  const double *x, *y, *vx, *vy;
  double *sfx, *sfy;
  uint32_t base;       // slot of joint 0
  const double *o0, *si0;  // initial opening and slip of joints holding a residual stress (engine/setup/prestress.h), or null
  double* soft;            // JointState::softening
  const uint8_t* unreached;  // JointState::unreached, or null where no material has a flawless interior
  uint8_t* onset;            // JointState::onset, or null alike
  double dt;
};

// One joint: forces, damage history, work, and (kSample) stored energy.
template <bool kSample>
inline void crack_one(const Columns& c, uint32_t j) {
  const auto& J = c.J;
  const auto& C = c.C;
  auto& JS = c.JS;
  const uint32_t s0 = c.base + 4 * j;
  const uint32_t nd[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
  double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};
  double psi_total = 0;
  if (!JS.broken[j]) {
    const uint32_t m = J.material[j];
    const Law L{J.f_t[j], J.f_s[j], J.o_p[j], J.s_p[j], J.o_t[j], J.s_t[j], C.a[m], C.b[m], C.c[m], C.form[m]};
    // Current frame: mean direction of the two faces, normal outward of side A.
    const joint::Frame F = joint::frame(c.x, c.y, nd);
    const double h = 0.5 * F.len, ux = F.ux, uy = F.uy, nx = F.nx, ny = F.ny;
    const double* px = F.px;
    const double* py = F.py;
    double* dmax[3] = {&JS.dmax0[j], &JS.dmax1[j], &JS.dmax2[j]};
    double tnx[3], tny[3];
    int failed = 0;
    const double oi = c.o0 ? c.o0[j] : 0.0, si = c.si0 ? c.si0[j] : 0.0;
    const double mu = C.shear_friction[m];
    // A flawless interior: an unreached joint takes no damage; a joint first damaged this step
    // is reported (onset), so that the fracture update marks its neighbours reached.
    const bool unreached = c.unreached && c.unreached[j];
    const bool fresh = c.onset && *dmax[0] == 0 && *dmax[1] == 0 && *dmax[2] == 0;
    for (int q = 0; q < 3; ++q) {
      const double o = px[q] * nx + py[q] * ny + oi, s = px[q] * ux + py[q] * uy + si;
      // The Coulomb term: in compression (sigma = 2 o f_t / o_p < 0) the shear strength is
      // f_s + mu |sigma|, its peak slip s_p scaled with it (the initial stiffness p / h0 kept).
      Law pressed;
      const Law* use = &L;
      if (mu > 0 && o < 0) {
        const double fs = crack::pressed_shear_strength(o, L.o_p, L.f_t, L.f_s, mu);
        pressed = L;
        pressed.s_p = crack::pressed_peak_slip(L.s_p, fs, L.f_s);
        pressed.f_s = fs;
        use = &pressed;
      }
      const Law& Lq = *use;
      const double d = unreached ? 0.0 : damage(Lq, o, s);
      double D = *dmax[q];
      if (d > D) {  // the history grows (written only then)
        D = d;
        *dmax[q] = D;
      }
      failed += D >= 1.0;
      double z = 1.0;
      if (D > 0) {
        double* e = c.soft + 6 * j + 2 * q;  // {D, z(D)} of the last time z was taken here
        if (e[0] != D) {
          e[0] = D;
          e[1] = crack::softening(D, L.a, L.b, L.c, L.form);
        }
        z = e[1];
      }
      double sig, tau, psi = 0;
      traction<kSample>(Lq, o, s, z, unreached, sig, tau, psi);
      tnx[q] = sig * nx + tau * ux;
      tny[q] = sig * ny + tau * uy;
      if (kSample) psi_total += joint::weight(q, h) * psi;
    }
    JS.failing[j] = failed >= 2;
    if (fresh && (*dmax[0] > 0 || *dmax[1] > 0 || *dmax[2] > 0)) c.onset[j] = 1;
    // Forces on side A pull it towards B (cohesion); side B takes the reaction.
    joint::forces(h, tnx, tny, fx, fy);
  }
  JS.work[j] += joint::commit(c.sfx, c.sfy, s0, nd, fx, fy, c.vx, c.vy, c.dt);
  if (kSample) JS.stored[j] = psi_total;
}

// The joints [begin, end): through the lane kernel where one is given (plain steps), the
// joints it leaves one at a time.
template <bool kSample>
void crack_range(const Model& model, State& state, double dt, uint32_t begin, uint32_t end, CrackKernel kernel,
                 bool coulomb) {
  const auto& J = model.joints;
  auto& JS = state.joints;
  const Columns c{J,
                  model.crack,
                  JS,
                  state.nodes.x.data(),
                  state.nodes.y.data(),
                  state.nodes.vx.data(),
                  state.nodes.vy.data(),
                  state.slots.fx.data(),
                  state.slots.fy.data(),
                  model.joint_slot_base,
                  J.o0.empty() ? nullptr : J.o0.data(),
                  J.s0.empty() ? nullptr : J.s0.data(),
                  JS.softening.data(),
                  JS.unreached.empty() ? nullptr : JS.unreached.data(),
                  JS.onset.empty() ? nullptr : JS.onset.data(),
                  dt};
  if (!kernel) {
    for (uint32_t j = begin; j != end; ++j) crack_one<kSample>(c, j);
    return;
  }
  const CrackColumns k{.i0 = J.i0.data(),
                       .i1 = J.i1.data(),
                       .j0 = J.j0.data(),
                       .j1 = J.j1.data(),
                       .o_p = J.o_p.data(),
                       .s_p = J.s_p.data(),
                       .f_t = J.f_t.data(),
                       .f_s = J.f_s.data(),
                       .broken = JS.broken.data(),
                       .dmax0 = JS.dmax0.data(),
                       .dmax1 = JS.dmax1.data(),
                       .dmax2 = JS.dmax2.data(),
                       .failing = JS.failing.data(),
                       .work = JS.work.data(),
                       .x = c.x,
                       .y = c.y,
                       .vx = c.vx,
                       .vy = c.vy,
                       .sfx = c.sfx,
                       .sfy = c.sfy,
                       .base = c.base,
                       .o0 = c.o0,
                       .si0 = c.si0,
                       .material = J.material.data(),
                       .shear_friction = coulomb ? model.crack.shear_friction.data() : nullptr,
                       .dt = dt};
  through_lanes(kernel, k, begin, end, [&](uint32_t j) { crack_one<kSample>(c, j); });
}

}  // namespace

void discrete_crack(const Model& model, State& state, const StepInfo& step, Lanes lanes, Part part) {
  const double dt = step.span();  // the interval its work stands for (StepInfo::level)
  const bool sample = step.sample;
  const LaneKernels* kernels = lane_kernels(lanes);
  const bool coulomb = std::any_of(model.crack.shear_friction.begin(), model.crack.shear_friction.end(),
                                   [](double mu) { return mu > 0; });
  const CrackKernel kernel = kernels ? kernels->crack : nullptr;
  for_part(model.crack_begin, model.crack_end, kTriangleGrain, part, [&](uint32_t b, uint32_t e) {
    if (sample)
      crack_range<true>(model, state, dt, b, e, nullptr, coulomb);
    else
      crack_range<false>(model, state, dt, b, e, kernel, coulomb);
  });
}

}  // namespace shatter
