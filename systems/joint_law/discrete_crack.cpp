#include "systems/joint_law/discrete_crack.h"

#include <algorithm>
#include <cmath>

#include "engine/parts.h"
#include "systems/joint_law/joint_frame.h"
#include "systems/two_lanes.h"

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

Extents extents(const CrackLaws& L, uint32_t m, double h0) {
  Extents e;
  e.o_p = 2.0 * h0 * L.f_t[m] / L.penalty[m];
  e.s_p = 2.0 * h0 * L.f_s[m] / L.penalty[m];
  e.exact_ok = true;
  if (L.energy_exact[m]) {
    // Mode I work to failure: f_t (2/3 o_p + o_t I_z) = G_I (physics.md section 3).
    const double rn = L.g1[m] - 2.0 / 3.0 * L.f_t[m] * e.o_p;
    const double rs = L.g2[m] - 2.0 / 3.0 * L.f_s[m] * e.s_p;
    e.exact_ok = rn > 0 && rs > 0;
    // Too low a penalty: keep the softening that dissipates G after the peak, so the excess
    // over G is the pre-peak work 2/3 f o_p; the builder reports it.
    e.o_t = (rn > 0 ? rn : L.g1[m]) / (L.f_t[m] * L.iz[m]);
    e.s_t = (rs > 0 ? rs : L.g2[m]) / (L.f_s[m] * L.iz[m]);
  } else {
    e.o_t = 3.0 * L.g1[m] / L.f_t[m];
    e.s_t = 3.0 * L.g2[m] / L.f_s[m];
  }
  return e;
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
// sample steps only) its recoverable energy density psi (J/m^2) at that damage.
template <bool kEnergy>
inline void traction(const Law& L, double o, double s, double z, double& sigma, double& tau, double& psi) {
  if (o < 0) {
    sigma = 2.0 * o * L.f_t / L.o_p;
    if (kEnergy) psi = L.f_t * o * o / L.o_p;
  } else if (o <= L.o_p) {
    const double r = o / L.o_p;
    sigma = (2.0 * r - r * r) * z * L.f_t;
    if (kEnergy) psi = z * L.f_t * L.o_p * (r * r - r * r * r / 3.0);
  } else {
    sigma = z * L.f_t;
    if (kEnergy) psi = z * L.f_t * (2.0 / 3.0 * L.o_p + (o - L.o_p));
  }
  const double as = std::abs(s), sg = s < 0 ? -1.0 : 1.0;
  if (as <= L.s_p) {
    const double r = as / L.s_p;
    tau = sg * (2.0 * r - r * r) * z * L.f_s;
    if (kEnergy) psi += z * L.f_s * L.s_p * (r * r - r * r * r / 3.0);
  } else {
    tau = sg * z * L.f_s;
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
  const double *o0, *si0;  // initial opening and slip of joints holding a residual stress (engine/prestress.h), or null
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
    const Law L{C.f_t[m], C.f_s[m], J.o_p[j], J.s_p[j], J.o_t[j], J.s_t[j], C.a[m], C.b[m], C.c[m], C.form[m]};
    // Current frame: mean direction of the two faces, normal outward of side A.
    const joint::Frame F = joint::frame(c.x, c.y, nd);
    const double h = 0.5 * F.len, ux = F.ux, uy = F.uy, nx = F.nx, ny = F.ny;
    const double* px = F.px;
    const double* py = F.py;
    double* dmax[3] = {&JS.dmax0[j], &JS.dmax1[j], &JS.dmax2[j]};
    double tnx[3], tny[3];
    int failed = 0;
    const double oi = c.o0 ? c.o0[j] : 0.0, si = c.si0 ? c.si0[j] : 0.0;
    for (int q = 0; q < 3; ++q) {
      const double o = px[q] * nx + py[q] * ny + oi, s = px[q] * ux + py[q] * uy + si;
      const double d = damage(L, o, s);
      double D = *dmax[q];
      if (d > D) {  // the history grows (written only then)
        D = d;
        *dmax[q] = D;
      }
      failed += D >= 1.0;
      const double z = D > 0 ? crack::softening(D, L.a, L.b, L.c, L.form) : 1.0;
      double sig, tau, psi = 0;
      traction<kSample>(L, o, s, z, sig, tau, psi);
      tnx[q] = sig * nx + tau * ux;
      tny[q] = sig * ny + tau * uy;
      if (kSample) psi_total += joint::weight(q, h) * psi;
    }
    JS.failing[j] = failed >= 2;
    // Forces on side A pull it towards B (cohesion); side B takes the reaction.
    joint::forces(h, tnx, tny, fx, fy);
  }
  JS.work[j] += joint::commit(c.sfx, c.sfy, s0, nd, fx, fy, c.vx, c.vy, c.dt);
  if (kSample) JS.stored[j] = psi_total;
}

#if defined(__SSE2__)
// Joints j and j + 1 together, two lanes of SSE2, where both are intact and undamaged and
// stay before both peaks at all three points (most joints, most steps): z = 1, no damage
// grows and neither fails, so crack_one reduces to the frame, the pre-peak tractions, the
// forces and the work. Each lane does crack_one's operations in crack_one's order (no
// contraction: -ffp-contract=off), so the results are bitwise the same; the branches become
// selects that pick what crack_one's branch would compute. Returns false, having written
// nothing, where either joint is outside that case; crack_one then takes it.
inline bool pre_peak_pair(const Columns& c, uint32_t j) {
  using two_lanes::load;
  using two_lanes::pick;
  const auto& J = c.J;
  const auto& C = c.C;
  auto& JS = c.JS;
  const uint32_t k = j + 1;
  if (JS.broken[j] | JS.broken[k]) return false;
  if (JS.dmax0[j] != 0 || JS.dmax1[j] != 0 || JS.dmax2[j] != 0 || JS.dmax0[k] != 0 || JS.dmax1[k] != 0 ||
      JS.dmax2[k] != 0)
    return false;
  const uint32_t a[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
  const uint32_t b[4] = {J.i0[k], J.i1[k], J.j0[k], J.j1[k]};
  __m128d X[4], Y[4];
  for (int n = 0; n < 4; ++n) {
    X[n] = load(c.x, a[n], b[n]);
    Y[n] = load(c.y, a[n], b[n]);
  }
  // joint::frame
  const __m128d tx = (X[1] - X[0]) + (X[3] - X[2]);
  const __m128d ty = (Y[1] - Y[0]) + (Y[3] - Y[2]);
  const __m128d len = _mm_sqrt_pd(tx * tx + ty * ty);
  const __m128d ux = tx / len, uy = ty / len, nx = uy, ny = -ux;
  const __m128d half = _mm_set1_pd(0.5);
  const __m128d dx0 = X[2] - X[0], dy0 = Y[2] - Y[0], dx1 = X[3] - X[1], dy1 = Y[3] - Y[1];
  const __m128d px[3] = {dx0, dx1, half * (dx0 + dx1)};
  const __m128d py[3] = {dy0, dy1, half * (dy0 + dy1)};
  const uint32_t mj = J.material[j], mk = J.material[k];
  const __m128d op = load(J.o_p.data(), j, k), sp = load(J.s_p.data(), j, k);
  const __m128d ft = _mm_set_pd(C.f_t[mk], C.f_t[mj]), fs = _mm_set_pd(C.f_s[mk], C.f_s[mj]);
  const __m128d zero = _mm_setzero_pd(), two = _mm_set1_pd(2.0), one = _mm_set1_pd(1.0);
  const __m128d oi = c.o0 ? load(c.o0, j, k) : zero, si = c.si0 ? load(c.si0, j, k) : zero;
  const __m128d sign = _mm_set1_pd(-0.0);
  __m128d ok = _mm_cmpeq_pd(zero, zero);
  __m128d tnx[3], tny[3];
  for (int q = 0; q < 3; ++q) {
    const __m128d o = (px[q] * nx + py[q] * ny) + oi, s = (px[q] * ux + py[q] * uy) + si;
    const __m128d as = _mm_andnot_pd(sign, s);
    // damage() is 0 where neither peak is passed (and a NaN falls back too).
    ok = _mm_and_pd(ok, _mm_and_pd(_mm_cmple_pd(o, op), _mm_cmple_pd(as, sp)));
    // traction(): compression penalty, or the pre-peak branch with z = 1.
    const __m128d r = o / op;
    const __m128d sig = pick(_mm_cmplt_pd(o, zero), two * o * ft / op, (two * r - r * r) * ft);
    const __m128d rs = as / sp;
    const __m128d sg = pick(_mm_cmplt_pd(s, zero), -one, one);
    const __m128d tau = sg * (two * rs - rs * rs) * fs;
    tnx[q] = sig * nx + tau * ux;
    tny[q] = sig * ny + tau * uy;
  }
  if (_mm_movemask_pd(ok) != 3) return false;
  // joint::forces
  const __m128d h = half * len;
  const __m128d h6 = h / _mm_set1_pd(6.0), h3 = h / _mm_set1_pd(3.0);
  const __m128d f0x = h6 * tnx[0] + h3 * tnx[2], f0y = h6 * tny[0] + h3 * tny[2];
  const __m128d f1x = h6 * tnx[1] + h3 * tnx[2], f1y = h6 * tny[1] + h3 * tny[2];
  const __m128d FX[4] = {f0x, f1x, -f0x, -f1x}, FY[4] = {f0y, f1y, -f0y, -f1y};
  // joint::commit
  const uint32_t sj = c.base + 4 * j, sk = sj + 4;
  const __m128d hdt = _mm_set1_pd(0.5 * c.dt);
  __m128d w = zero;
  for (int n = 0; n < 4; ++n) {
    const __m128d gx = load(c.sfx, sj + n, sk + n), gy = load(c.sfy, sj + n, sk + n);
    w = w - hdt * ((gx + FX[n]) * load(c.vx, a[n], b[n]) + (gy + FY[n]) * load(c.vy, a[n], b[n]));
    _mm_storel_pd(c.sfx + sj + n, FX[n]);
    _mm_storeh_pd(c.sfx + sk + n, FX[n]);
    _mm_storel_pd(c.sfy + sj + n, FY[n]);
    _mm_storeh_pd(c.sfy + sk + n, FY[n]);
  }
  JS.failing[j] = 0;
  JS.failing[k] = 0;
  JS.work[j] += _mm_cvtsd_f64(w);
  JS.work[k] += _mm_cvtsd_f64(_mm_unpackhi_pd(w, w));
  return true;
}
#endif

// The joints [begin, end).
template <bool kSample>
void crack_range(const Model& model, State& state, double dt, uint32_t begin, uint32_t end, bool pairs) {
  const auto& J = model.joints;
  const Columns c{J,
                  model.crack,
                  state.joints,
                  state.nodes.x.data(),
                  state.nodes.y.data(),
                  state.nodes.vx.data(),
                  state.nodes.vy.data(),
                  state.slots.fx.data(),
                  state.slots.fy.data(),
                  model.joint_slot_base,
                  J.o0.empty() ? nullptr : J.o0.data(),
                  J.s0.empty() ? nullptr : J.s0.data(),
                  dt};
  for (uint32_t j = begin; j != end;) {
#if defined(__SSE2__)
    if (!kSample && pairs && j + 1 != end && pre_peak_pair(c, j)) {
      j += 2;
      continue;
    }
#endif
    crack_one<kSample>(c, j);
    ++j;
  }
}

}  // namespace

void discrete_crack(const Model& model, State& state, const StepInfo& step, Lanes lanes, Part part) {
  const double dt = step.dt;
  const bool sample = step.sample;
  for_part(model.crack_begin, model.crack_end, kTriangleGrain, part, [&](uint32_t b, uint32_t e) {
    if (sample)
      crack_range<true>(model, state, dt, b, e, false);
    else
      crack_range<false>(model, state, dt, b, e, lanes == Lanes::two);
  });
}

}  // namespace shatter
