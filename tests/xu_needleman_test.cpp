// Interface law (improved Xu-Needleman with damage-plasticity) under displacement control,
// Table 2 data (f_t 5 MPa, f_s 2 MPa, G 450 J/m^2), against closed forms written here from
// physics.md section 4; and one interface joint driven through the system.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include <spdlog/fmt/fmt.h>

#include "engine/core/step.h"
#include "systems/joint_law/xu_needleman.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

constexpr double kFt = 5e6, kFs = 2e6, kG = 450.0;
const double kE = std::exp(1.0);
const double kDn = kG / (kE * kFt), kDs = kG / (std::sqrt(kE) * kFs);
const double kKn = kG / (kDn * kDn), kKt = kG / (kDs * kDs);
const double kOt = 3 * kG / kFt, kSt = 3 * kG / kFs;
const double kOpl = 0.5 * (kDn + kOt), kSpl = 0.5 * (kDs + kSt);

InterfaceLaws table2() {
  InterfaceLaws L;
  L.body_a = {0};
  L.body_b = {1};
  L.f_t = {kFt};
  L.f_s = {kFs};
  L.g1 = {kG};
  L.g2 = {kG};
  L.delta_n = {kDn};
  L.delta_s = {kDs};
  L.k_n = {kKn};
  L.k_t = {kKt};
  L.k_c = {kKn};
  L.o_t = {kOt};
  L.s_t = {kSt};
  L.o_pl = {kOpl};
  L.s_pl = {kSpl};
  return L;
}

double Fn(double k) { return kKn * k * std::exp(-k / kDn); }
double Ft(double k) { return kKt * k * std::exp(-k * k / (2 * kDs * kDs)); }

// Work to failure along a path (o(l), s(l)), l in [0, 1], in n steps (trapezoidal), at one
// integration point of the law. Stops when the point fails (the traction then drops to zero).
double work_to_failure(const std::function<void(double, double&, double&)>& path, int n, bool& failed) {
  const InterfaceLaws L = table2();
  xn::Point p;
  double w = 0, o0 = 0, s0 = 0, tn0 = 0, tt0 = 0;
  failed = false;
  for (int i = 1; i <= n && !failed; ++i) {
    double o, s, tn, tt;
    path(static_cast<double>(i) / n, o, s);
    failed = xn::update(L, 0, o, s, p, tn, tt);
    w += 0.5 * (tn + tn0) * (o - o0) + 0.5 * (tt + tt0) * (s - s0);
    o0 = o;
    s0 = s;
    tn0 = tn;
    tt0 = tt;
  }
  return w;
}

// The law as physics.md writes it, each F, pbar and g taking its own exponential: the oracle
// for the system's update, which takes each history value's exponential once.
bool update_written_out(const InterfaceLaws& L, double o, double s, xn::Point& p, double& tn, double& tt) {
  const double dn = L.delta_n[0], ds = L.delta_s[0], Kn = L.k_n[0], Kt = L.k_t[0];
  auto Fn = [&](double k) { return Kn * k * std::exp(-k / dn); };
  auto Ft = [&](double k) { return Kt * k * std::exp(-k * k / (2 * ds * ds)); };
  auto pbar_n = [&](double k) { return std::min(k * (1 - std::exp(-k / dn)), L.o_pl[0]); };
  auto pbar_t = [&](double k) { return std::min(k * (1 - std::exp(-k * k / (2 * ds * ds))), L.s_pl[0]); };
  const double gn = (1 + p.kn / dn) * std::exp(-p.kn / dn);
  const double se = s - p.pt;
  const double kut = p.kt > 0 ? Ft(p.kt) / (p.kt - pbar_t(p.kt)) : Kt;
  const double trial = kut * se;
  if (std::abs(trial) <= Ft(p.kt)) {
    tt = gn * trial;
  } else {
    const double k2 = std::abs(se) + pbar_t(p.kt);
    const double sg = se < 0 ? -1.0 : 1.0;
    p.pt += sg * (pbar_t(k2) - pbar_t(p.kt));
    p.kt = k2;
    tt = sg * gn * Ft(k2);
  }
  const double gt = std::exp(-p.kt * p.kt / (2 * ds * ds));
  if (o - p.pn <= 0) {
    tn = L.k_c[0] * (o - p.pn);
  } else if (o > p.kn) {
    p.kn = o;
    p.pn = pbar_n(p.kn);
    tn = gt * Fn(p.kn);
  } else {
    const double kun = Fn(p.kn) / (p.kn - p.pn);
    tn = gt * kun * (o - p.pn);
  }
  const double a = p.kn / L.o_t[0], b = p.kt / L.s_t[0];
  if (a * a + b * b >= 1.0) {
    tn = tt = 0.0;
    return true;
  }
  return false;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

// Random walks of opening and slip through every branch (loading, unloading, compression,
// shear growth and reversal, failure): the update gives the written-out law's bits exactly
// (tolerance 0: the same operations on the same values; only repeated exp calls are gone).
TEST(XuNeedleman, EachExponentialOnceGivesTheWrittenOutLawBitwise) {
  const InterfaceLaws L = table2();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  int branches[5] = {0, 0, 0, 0, 0};  // compression, normal loading, unloading, shear growth, failure
  for (int walk = 0; walk < 200; ++walk) {
    xn::Point p, q;
    double o = 0, s = 0;
    const double so = 0.02 * kOt * (1 + walk % 5), ss = 0.02 * kSt * (1 + walk % 3);
    for (int i = 0; i < 400; ++i) {
      o += so * step(rng) + 0.1 * so * (walk % 2);
      s += ss * step(rng);
      const xn::Point before = p;
      double tn, tt, rn, rt;
      const bool f1 = xn::update(L, 0, o, s, p, tn, tt);
      const bool f2 = update_written_out(L, o, s, q, rn, rt);
      branches[0] += o - before.pn <= 0;
      branches[1] += p.kn > before.kn;
      branches[2] += o - before.pn > 0 && p.kn == before.kn;
      branches[3] += p.kt > before.kt;
      branches[4] += f1;
      ASSERT_EQ(f1, f2);
      ASSERT_TRUE(same_bits(tn, rn) && same_bits(tt, rt)) << walk << " " << i << ": " << tn << " " << rn << ", " << tt << " " << rt;
      ASSERT_TRUE(same_bits(p.kn, q.kn) && same_bits(p.kt, q.kt) && same_bits(p.pn, q.pn) && same_bits(p.pt, q.pt));
      if (f1) break;
    }
  }
  for (int b : branches) EXPECT_GT(b, 50);
}

namespace {

}  // namespace

// The derived oracles of physics.md: peaks 5.000 MPa at 0.03311 mm and 2.000 MPa at
// 0.13647 mm; plastic limits 0.1516 mm and 0.406 mm by Eqs 27-28.
TEST(XuNeedleman, CharacteristicNumbers) {
  EXPECT_NEAR(kDn * 1e3, 0.03311, 5e-5);
  EXPECT_NEAR(kDs * 1e3, 0.13647, 5e-5);
  EXPECT_NEAR(Fn(kDn) / 1e6, 5.000, 1e-9);
  EXPECT_NEAR(Ft(kDs) / 1e6, 2.000, 1e-9);
  EXPECT_NEAR(kOpl * 1e3, 0.1516, 5e-4);
  EXPECT_NEAR(kSpl * 1e3, 0.406, 5e-4);
}

// Monotonic opening and sliding: the tractions follow the envelopes at 20 points (1e-10),
// with the peak at delta_n and delta_s.
TEST(XuNeedleman, EnvelopeTractions) {
  const InterfaceLaws L = table2();
  xn::Point pn, pt;
  for (int i = 1; i <= 20; ++i) {
    const double o = 0.9 * kOt * i / 20, s = 0.9 * kSt * i / 20;
    double tn, tt;
    xn::update(L, 0, o, 0, pn, tn, tt);
    EXPECT_NEAR(tn, Fn(o), 1e-10 * kFt) << "opening " << o;
    EXPECT_NEAR(tt, 0.0, 1e-10 * kFt);
    xn::update(L, 0, 0, s, pt, tn, tt);
    EXPECT_NEAR(tt, Ft(s), 1e-10 * kFs) << "slip " << s;
    EXPECT_NEAR(tn, 0.0, 1e-10 * kFt);
  }
}

// Phase 2 (offset below the plastic limit): unloading runs with the initial stiffness K_n
// and leaves the offset pbar(k) = k (1 - exp(-k/delta_n)); phase 3 (offset at the limit):
// unloading runs along the secant to the plastic limit; reloading is elastic back to the
// envelope in both.
TEST(XuNeedleman, UnloadingPhases) {
  const InterfaceLaws L = table2();
  for (double k : {0.6 * kDn, 5.0 * kDn}) {
    xn::Point p;
    double tn, tt;
    xn::update(L, 0, k, 0, p, tn, tt);
    const double pbar = std::min(k * (1 - std::exp(-k / kDn)), kOpl);
    EXPECT_NEAR(p.pn, pbar, 1e-15);
    const bool phase2 = k * (1 - std::exp(-k / kDn)) < kOpl;
    const double slope = phase2 ? kKn : Fn(k) / (k - kOpl);
    for (double f : {0.8, 0.5, 0.2}) {
      const double o = pbar + f * (k - pbar);
      xn::update(L, 0, o, 0, p, tn, tt);
      EXPECT_NEAR(tn, slope * (o - pbar), 1e-9 * kFt) << (phase2 ? "phase 2" : "phase 3") << " at " << f;
    }
    xn::update(L, 0, pbar, 0, p, tn, tt);
    EXPECT_NEAR(tn, 0.0, 1e-6);
    xn::update(L, 0, k, 0, p, tn, tt);  // reload to where it left the envelope
    EXPECT_NEAR(tn, Fn(k), 1e-9 * kFt);
    xn::update(L, 0, 1.01 * k, 0, p, tn, tt);  // and on along the envelope
    EXPECT_NEAR(tn, Fn(1.01 * k), 1e-9 * kFt);
  }
  EXPECT_LT(0.6 * kDn * (1 - std::exp(-0.6)), kOpl);  // the first case is phase 2
  EXPECT_GT(5.0 * kDn * (1 - std::exp(-5.0)), kOpl);  // the second is phase 3
}

// Dissipation to failure: Mode I G (1 - (1 + 3e) e^{-3e}) = 448.8 J/m^2 and Mode II 450.0
// J/m^2 within 0.5 %, monotonic and with 8 unload-reload cycles; proportional mixed paths at
// 15, 45 and 75 degrees within 1 % of G.
TEST(XuNeedleman, DissipationToFailure) {
  const double x = 3 * kE, mode1 = kG * (1 - (1 + x) * std::exp(-x));
  EXPECT_NEAR(mode1, 448.8, 0.05);
  bool failed;
  const double w1 = work_to_failure([](double l, double& o, double& s) { o = 1.2 * kOt * l; s = 0; }, 200000, failed);
  EXPECT_TRUE(failed);
  EXPECT_NEAR(w1 / mode1, 1.0, 5e-3) << w1;
  const double w2 = work_to_failure([](double l, double& o, double& s) { o = 0; s = 1.2 * kSt * l; }, 200000, failed);
  EXPECT_TRUE(failed);
  EXPECT_NEAR(w2 / 450.0, 1.0, 5e-3) << w2;
  // Eight unload-reload cycles on the way, each to a larger peak and back to zero (through
  // the plastic offset into compression, which is elastic), then on to failure: a
  // continuous path in nine segments.
  auto cyclic = [](double max) {
    return [max](double l, double& v) {
      const double t = l * 9.0;
      const int c = std::min(static_cast<int>(t), 8);
      const double f = t - c;
      const double peak = max * (c + 1) / 12.0;
      v = c < 8 ? (f < 0.5 ? 2 * f * peak : 2 * (1 - f) * peak) : f * max;
    };
  };
  auto cyc_n = cyclic(1.2 * kOt);
  const double w1c = work_to_failure([&](double l, double& o, double& s) { cyc_n(l, o); s = 0; }, 400000, failed);
  EXPECT_TRUE(failed);
  EXPECT_NEAR(w1c / mode1, 1.0, 5e-3) << w1c;
  auto cyc_t = cyclic(1.2 * kSt);
  const double w2c = work_to_failure([&](double l, double& o, double& s) { o = 0; cyc_t(l, s); }, 400000, failed);
  EXPECT_TRUE(failed);
  EXPECT_NEAR(w2c / 450.0, 1.0, 5e-3) << w2c;
  for (double deg : {15.0, 45.0, 75.0}) {
    const double th = deg * M_PI / 180;
    const double w = work_to_failure(
        [&](double l, double& o, double& s) {
          o = 1.5 * kOt * std::cos(th) * l;
          s = 1.5 * kSt * std::sin(th) * l;
        },
        200000, failed);
    EXPECT_TRUE(failed) << deg;
    EXPECT_NEAR(w / kG, 1.0, 0.01) << deg << " degrees: " << w;
    std::printf("mixed %.0f deg: %.2f J/m^2\n", deg, w);
  }
  std::printf("mode I %.2f (expected %.2f), mode II %.2f, with cycles %.2f / %.2f J/m^2\n", w1, mode1, w2, w1c, w2c);
}

// Compression causes no damage (history and offsets stay zero, traction K_c o); shear
// reversal never reduces the slip history, and the work done stays bounded by G_II.
TEST(XuNeedleman, CompressionAndShearReversal) {
  const InterfaceLaws L = table2();
  xn::Point p;
  double tn, tt;
  for (int i = 1; i <= 10; ++i) {
    const double o = -1e-4 * i;
    xn::update(L, 0, o, 0, p, tn, tt);
    EXPECT_EQ(p.kn, 0.0);
    EXPECT_EQ(p.pn, 0.0);
    EXPECT_NEAR(tn, kKn * o, 1e-9 * std::abs(kKn * o));
  }
  xn::Point q;
  double last_k = 0, w = 0, s0 = 0, t0 = 0;
  bool failed = false;
  for (int cycle = 0; cycle < 40 && !failed; ++cycle) {
    for (int i = 0; i < 400 && !failed; ++i) {
      const double ph = 2 * M_PI * (cycle + i / 400.0);
      const double s = 0.8 * kDs * std::sin(ph);
      failed = xn::update(L, 0, 0, s, q, tn, tt);
      EXPECT_GE(q.kt, last_k - 1e-18) << "the slip history decreased";
      last_k = q.kt;
      w += 0.5 * (tt + t0) * (s - s0);
      s0 = s;
      t0 = tt;
    }
  }
  EXPECT_GT(last_k, kDs);  // reversal accumulates the history past the peak
  EXPECT_LT(w, 1.01 * kG);
}

// Through the system: a glass square and a PVB square meshed together share a conforming
// boundary with interface joints; moving the PVB rigidly away opens them uniformly, and the
// work the system accumulates per unit length to failure is the Mode I value within 0.5 %.
TEST(XuNeedleman, InterfaceJointsThroughTheSystem) {
  const std::string s =
      std::string("[time]\nend = 1.0\n") + glass_material() +
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
      "[[bodies]]\nname = \"glass\"\nmaterial = \"glass\"\nmesh_size = 0.0005\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.002, 0.001] }\n"
      "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.0003\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.001], max = [0.002, 0.002] }\n"
      "[[interfaces]]\nbetween = [\"glass\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n";
  World w = world_from(s);
  const auto& J = w.model.joints;
  ASSERT_GT(w.model.xn_end, w.model.xn_begin);
  double length = 0;
  for (uint32_t j = w.model.xn_begin; j < w.model.xn_end; ++j) {
    length += J.h0[j];
    // Conforming: both sides start at the same points; side A is glass, B is PVB.
    EXPECT_EQ(w.model.nodes.x0[J.i0[j]], w.model.nodes.x0[J.j0[j]]);
    EXPECT_EQ(w.model.nodes.y0[J.i1[j]], w.model.nodes.y0[J.j1[j]]);
    EXPECT_EQ(w.model.bodies.name[w.model.triangles.body[J.tri_a[j]]], "glass");
  }
  EXPECT_NEAR(length, 0.002, 1e-12);
  const double dt = 1e-9, x = 3 * kE, mode1 = kG * (1 - (1 + x) * std::exp(-x));
  const int n = 20000;
  double prev = 0;
  for (int i = 1; i <= n; ++i) {
    const double o = 1.1 * kOt * i / n;
    for (std::size_t k = 0; k < w.model.nodes.size(); ++k)
      if (w.model.nodes.body[k] == 1) {
        w.state.nodes.vy[k] = (o - prev) / dt;
        w.state.nodes.y[k] = w.model.nodes.y0[k] + o;
      }
    prev = o;
    StepInfo info = StepInfo::fixed(dt);
    xu_needleman(w.model, w.state, info);
  }
  double work = 0;
  bool all_failing = true;
  for (uint32_t j = w.model.xn_begin; j < w.model.xn_end; ++j) {
    work += w.state.joints.work[j];
    all_failing = all_failing && w.state.joints.failing[j];
  }
  EXPECT_TRUE(all_failing);
  EXPECT_NEAR(work / length / mode1, 1.0, 5e-3) << work / length;
}

// A 90 degree peel: a 1 mm PVB strip bonded to a fixed substrate along 40 mm, its left end
// pulled at (2, 2) m/s so that the peeled arm stays vertical over the advancing front. In the
// steady window (after 2 ms), the energy balance per unit of new broken length,
// (dW_ext - dE_kin - dE_strain - dE_joint) / dl, equals the Mode I work to failure 448.8 J/m^2
// within 5 % (rates by least squares over the window; the broken length grows in steps of
// one joint, 0.5 mm). The strip uses a stable Mooney-Rivlin fit (mu2 = 0, the seed's
// small-strain modulus): the seed's fit loses stability at the pulled corner (see the PVB tests).
TEST(XuNeedleman, NinetyDegreePeelEnergyBalance) {
  const std::string s =
      "[time]\nend = 6e-3\n[output]\nseries_every = 2e-5\n"
      "[materials.substrate]\ndensity = 2500.0\nyoung = 0.2e9\npoisson = 0.2\n"
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\nmu1 = 1.948e6\nmu2 = 0.0\ndensity = 1100.0\n"
      "[[bodies]]\nname = \"substrate\"\nmaterial = \"substrate\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [0.0, -0.003], max = [0.04, 0.0] }\n"
      "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = 0.0005\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.04, 0.001] }\n"
      "[[interfaces]]\nbetween = [\"substrate\", \"strip\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n"
      "[[supports]]\nbody = \"substrate\"\nmin = [0.0, -0.003]\nmax = [0.04, 0.0]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.001]\nvelocity = [2.0, 2.0]\n"
      "[contact]\npairs = [[\"substrate\", \"strip\"]]\n";
  World w = world_from(s);
  std::vector<double> t, l, W, K, S, J;
  const uint64_t steps = static_cast<uint64_t>(6e-3 / w.model.dt);
  const uint64_t every = static_cast<uint64_t>(2e-5 / w.model.dt);
  advance(w, steps, 2, every, [&](const World& wd, double time) {
    if (time < 2e-3) return;
    double broken = 0;
    for (uint32_t j = wd.model.xn_begin; j < wd.model.xn_end; ++j)
      if (wd.state.joints.broken[j]) broken += wd.model.joints.h0[j];
    const auto& e = wd.state.energy;
    t.push_back(time);
    l.push_back(broken);
    W.push_back(e.external_work);
    K.push_back(e.kinetic);
    S.push_back(e.strain);
    J.push_back(e.joint_stored);
  });
  auto slope = [&](const std::vector<double>& y) {
    double mt = 0, my = 0;
    for (std::size_t i = 0; i < t.size(); ++i) mt += t[i], my += y[i];
    mt /= t.size();
    my /= t.size();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < t.size(); ++i) num += (t[i] - mt) * (y[i] - my), den += (t[i] - mt) * (t[i] - mt);
    return num / den;
  };
  ASSERT_GT(t.size(), 50u);
  const double front = slope(l);
  EXPECT_GT(front, 1.0) << "the peel front does not advance steadily";
  const double per_length = (slope(W) - slope(K) - slope(S) - slope(J)) / front;
  const double x = 3 * kE, mode1 = kG * (1 - (1 + x) * std::exp(-x));
  std::printf("peel: front speed %.3f m/s, energy per unit broken length %.1f J/m^2 (G_I to failure %.1f)\n", front,
              per_length, mode1);
  EXPECT_NEAR(per_length / mode1, 1.0, 0.05);
}
