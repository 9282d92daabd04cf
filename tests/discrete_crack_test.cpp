// Discrete crack law: tractions, dissipated energy and no healing, against a closed form
// written here from physics.md section 3 (independently of the system's code).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include <spdlog/fmt/fmt.h>

#include "engine/core/step.h"
#include "systems/joint_law/discrete_crack.h"
#include "systems/lanes/kernels.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

constexpr double kE = 70e9, kFt = 45e6, kFs = 30e6, kG1 = 10.0, kG2 = 14.0, kP = 10 * kE;

// The law as the physics spec writes it.
struct Closed {
  double a = 1.2, b = -1.0, c = 1.0;
  bool munjiza = true, exact = true;
  double h0 = 0, op = 0, sp = 0, ot = 0, st = 0;

  double z(double D) const {
    const double ab = a + b;
    const double k = munjiza ? (a + c * b) / (ab * (1 - ab)) : a + c * b / (ab * (1 - ab));
    return (1 - (ab - 1) / ab * std::exp(D * k)) * (a * (1 - D) + b * std::pow(1 - D, c));
  }
  double iz() const {  // trapezoid with 1e5 intervals
    const int n = 100000;
    double s = 0.5 * (z(0) + z(1));
    for (int i = 1; i < n; ++i) s += z(static_cast<double>(i) / n);
    return s / n;
  }
  void setup(double h) {
    h0 = h;
    op = 2 * h * kFt / kP;
    sp = 2 * h * kFs / kP;
    const double I = iz();
    ot = exact ? (kG1 - 2.0 / 3.0 * kFt * op) / (kFt * I) : 3 * kG1 / kFt;
    st = exact ? (kG2 - 2.0 / 3.0 * kFs * sp) / (kFs * I) : 3 * kG2 / kFs;
  }
  double damage(double o, double s) const {
    const double as = std::abs(s);
    double D = 0;
    if (o > op && as > sp) D = std::hypot((o - op) / ot, (as - sp) / st);
    else if (o > op) D = (o - op) / ot;
    else if (as > sp) D = (as - sp) / st;
    return std::min(D, 1.0);
  }
  void traction(double o, double s, double D, double& sig, double& tau) const {
    const double zz = z(D);
    if (o < 0) sig = 2 * o * kFt / op;
    else if (o <= op) sig = (2 * o / op - (o / op) * (o / op)) * zz * kFt;
    else sig = zz * kFt;
    const double as = std::abs(s);
    const double t = as <= sp ? (2 * as / sp - (as / sp) * (as / sp)) * zz * kFs : zz * kFs;
    tau = s < 0 ? -t : t;
  }
};

std::string material(const Closed& c) {
  return fmt::format(
      "[materials.glass.fracture]\ntensile_strength = {}\nshear_strength = {}\nfracture_energy = {}\n"
      "fracture_energy_shear = {}\npenalty = {}\nsoftening = {{ a = {}, b = {}, c = {} }}\n"
      "softening_form = \"{}\"\nenergy = \"{}\"\n",
      kFt, kFs, kG1, kG2, kP, c.a, c.b, c.c, c.munjiza ? "munjiza" : "as_printed", c.exact ? "exact" : "y_geo");
}

// A 1 mm square (Gmsh gives four triangles around a centre node); joint 0 is studied.
// Moving its triangle B rigidly gives a uniform jump along joint 0, with the frame of its
// side A unchanged (the other joints of B move too, but only joint 0 is read).
struct OneJoint {
  World w;
  uint32_t j = 0;
  double nx = 0, ny = 0, tx = 0, ty = 0, h0 = 0;
  std::vector<uint32_t> b_nodes;

  explicit OneJoint(const Closed& c) : OneJoint(material(c)) {}
  explicit OneJoint(const std::string& fracture_table) {
    std::string s = plate_scene(1e-3, 1e-3, 5e-3, 1e-6) + fracture_table;
    w = world_from(s);
    if (w.model.joints.size() == 0) throw std::runtime_error("expected joints");
    const auto& J = w.model.joints;
    const auto& N = w.model.nodes;
    tx = N.x0[J.i1[0]] - N.x0[J.i0[0]];
    ty = N.y0[J.i1[0]] - N.y0[J.i0[0]];
    h0 = std::hypot(tx, ty);
    tx /= h0;
    ty /= h0;
    nx = ty;
    ny = -tx;
    const auto& T = w.model.triangles;
    const uint32_t tb = J.tri_b[0];
    b_nodes = {T.n0[tb], T.n1[tb], T.n2[tb]};
  }
  // Place B at jump (o, s) from A, with the velocity that took it there in time dt.
  void set_jump(double o, double s, double dt) {
    const auto& N = w.model.nodes;
    for (uint32_t n : b_nodes) {
      const double x = N.x0[n] + o * nx + s * tx, y = N.y0[n] + o * ny + s * ty;
      w.state.nodes.vx[n] = dt > 0 ? (x - w.state.nodes.x[n]) / dt : 0.0;
      w.state.nodes.vy[n] = dt > 0 ? (y - w.state.nodes.y[n]) / dt : 0.0;
      w.state.nodes.x[n] = x;
      w.state.nodes.y[n] = y;
    }
  }
  void evaluate(double dt) {
    StepInfo info = StepInfo::fixed(dt, 0, true);
    discrete_crack(w.model, w.state, info);
  }
  // Traction on side A recovered from the slot force of node i0: F = h/2 T.
  void traction(double& sig, double& tau) const {
    const uint32_t s0 = w.model.joint_slot_base;
    const double fx = w.state.slots.fx[s0], fy = w.state.slots.fy[s0];
    sig = 2 * (fx * nx + fy * ny) / h0;
    tau = 2 * (fx * tx + fy * ty) / h0;
  }
};

// Drive the joint along a path (o(l), s(l)), l in [0, 1], in n steps; returns the work per
// unit length the system accumulated.
double drive(OneJoint& J, const std::function<void(double, double&, double&)>& path, int n) {
  const double dt = 1e-9;
  for (int i = 1; i <= n; ++i) {
    double o, s;
    path(static_cast<double>(i) / n, o, s);
    J.set_jump(o, s, dt);
    J.evaluate(dt);
  }
  return J.w.state.joints.work[0] / J.h0;
}

}  // namespace

// Tractions at 20 points of an opening path (from compression through the peak into the
// softening branch), a sliding path (both signs) and a mixed path: relative 1e-10 of the
// strength (the closed form and the kernel differ only by round-off).
TEST(DiscreteCrack, TractionsEqualClosedForm) {
  Closed c;
  OneJoint J(c);
  c.setup(J.h0);
  struct Path {
    const char* name;
    std::function<void(int, double&, double&)> at;
  };
  const std::vector<Path> paths{
      {"opening", [&](int i, double& o, double& s) { o = (-0.3 + 1.25 * i / 19.0) * (c.op + c.ot); s = 0; }},
      {"sliding", [&](int i, double& o, double& s) { o = 0; s = (i < 5 ? -0.2 * i / 4.0 : 1.1 * (i - 5) / 14.0) * (c.sp + c.st); }},
      {"mixed", [&](int i, double& o, double& s) { o = 0.6 * i / 19.0 * (c.op + c.ot); s = -0.7 * i / 19.0 * (c.sp + c.st); }},
  };
  for (const auto& p : paths) {
    OneJoint K(c);
    double dmax = 0;
    for (int i = 0; i < 20; ++i) {
      double o, s;
      p.at(i, o, s);
      K.set_jump(o, s, 0);
      K.evaluate(1e-9);
      dmax = std::max(dmax, c.damage(o, s));
      double sig_c, tau_c, sig, tau;
      c.traction(o, s, dmax, sig_c, tau_c);
      K.traction(sig, tau);
      EXPECT_NEAR(sig, sig_c, 1e-10 * kFt) << p.name << " point " << i << " o=" << o << " s=" << s;
      EXPECT_NEAR(tau, tau_c, 1e-10 * kFt) << p.name << " point " << i << " o=" << o << " s=" << s;
    }
    EXPECT_GT(dmax, 0.3) << p.name << ": the path must reach the softening branch";
  }
}

// Work to failure per unit length: Mode I f_t (2/3 o_p + o_t I_z), Mode II the same with
// f_s, s_p, s_t; a 45 degree path against a fine quadrature of the closed form along the
// same path. Within 1 % for every option; with energy = "exact", G itself within 1 %.
TEST(DiscreteCrack, DissipatedEnergyPerUnitLength) {
  for (bool munjiza : {true, false}) {
    for (bool exact : {true, false}) {
      Closed c;
      c.munjiza = munjiza;
      c.exact = exact;
      OneJoint probe(c);
      c.setup(probe.h0);
      const double I = c.iz();
      const std::string tag = std::string(munjiza ? "munjiza" : "as_printed") + (exact ? "/exact" : "/y_geo");
      {
        OneJoint J(c);
        const double w = drive(J, [&](double l, double& o, double& s) { o = 1.05 * l * (c.op + c.ot); s = 0; }, 20000);
        const double expected = kFt * (2.0 / 3.0 * c.op + c.ot * I);
        EXPECT_NEAR(w / expected, 1.0, 0.01) << tag << " mode I";
        if (exact) {
          EXPECT_NEAR(w / kG1, 1.0, 0.01) << tag << " mode I = G_I";
        }
        EXPECT_TRUE(J.w.state.joints.failing[0]) << tag;
      }
      {
        OneJoint J(c);
        const double w = drive(J, [&](double l, double& o, double& s) { o = 0; s = 1.05 * l * (c.sp + c.st); }, 20000);
        const double expected = kFs * (2.0 / 3.0 * c.sp + c.st * I);
        EXPECT_NEAR(w / expected, 1.0, 0.01) << tag << " mode II";
        if (exact) {
          EXPECT_NEAR(w / kG2, 1.0, 0.01) << tag << " mode II = G_II";
        }
      }
      {
        // 45 degrees: o = s = l L, L large enough to fail.
        const double L = 1.05 * std::max(c.op + c.ot, c.sp + c.st);
        OneJoint J(c);
        const double w = drive(J, [&](double l, double& o, double& s) { o = s = l * L; }, 20000);
        double ref = 0, dmax = 0, sp = 0, tp = 0;
        const int n = 200000;
        for (int i = 1; i <= n; ++i) {
          const double o = L * i / n;
          dmax = std::max(dmax, c.damage(o, o));
          double sg, ta;
          c.traction(o, o, dmax, sg, ta);
          ref += 0.5 * ((sg + sp) + (ta + tp)) * L / n;
          sp = sg;
          tp = ta;
        }
        EXPECT_NEAR(w / ref, 1.0, 0.01) << tag << " 45 degrees";
      }
    }
  }
}

// A joint loaded past its peak to D = 0.5, unloaded to zero and reloaded does not regain
// strength: the reload never exceeds z(0.5) f_t and meets the envelope where it left it.
TEST(DiscreteCrack, DamagedJointDoesNotHeal) {
  Closed c;
  OneJoint J(c);
  c.setup(J.h0);
  const double o_half = c.op + 0.5 * c.ot;
  double sig, tau;
  for (int i = 1; i <= 100; ++i) {
    J.set_jump(o_half * i / 100, 0, 0);
    J.evaluate(1e-9);
  }
  J.traction(sig, tau);
  const double at_half = sig;
  EXPECT_NEAR(at_half, c.z(0.5) * kFt, 1e-10 * kFt);
  for (int i = 99; i >= 0; --i) {
    J.set_jump(o_half * i / 100, 0, 0);
    J.evaluate(1e-9);
  }
  double peak = 0;
  for (int i = 1; i <= 100; ++i) {
    J.set_jump(o_half * i / 100, 0, 0);
    J.evaluate(1e-9);
    J.traction(sig, tau);
    peak = std::max(peak, sig);
  }
  EXPECT_LE(peak, c.z(0.5) * kFt * (1 + 1e-12));
  EXPECT_LT(peak, 0.9 * kFt);
  EXPECT_NEAR(sig, at_half, 1e-10 * kFt);
  // Round-off of the positions (1e-19 m) over o_t (3e-7 m) and the frame: 1e-9 is ample.
  EXPECT_NEAR(J.w.state.joints.dmax2[0], 0.5, 1e-9);
}

// FTG strength with the material's penalty too low for the exact energy (a hard case):
// f_t = 150 MPa, p = 10 E and a 0.7 mm edge need p > 4/3 h f_t^2 / G = 2.1e12 Pa. The joint
// takes the penalty 4/3 h0 f_t^2 / (s G) (s = pre_peak_share: 1/2 by default, and 0.9), so
// its work to failure is G, within the tolerance of the exact-energy test above.
TEST(DiscreteCrack, FtgStrengthWithTooLowAPenaltyKeepsTheExactEnergy) {
  const double ft = 150e6;
  for (double share : {0.5, 0.9}) {
    OneJoint J(fmt::format("[materials.glass.fracture]\ntensile_strength = {}\nfracture_energy = {}\n{}", ft, kG1,
                           share == 0.5 ? std::string() : fmt::format("pre_peak_share = {}\n", share)));
    ASSERT_GT(4.0 / 3.0 * J.h0 * ft * ft / kG1, kP);  // the case is the one named
    const double p = 4.0 / 3.0 * J.h0 * ft * ft / (share * kG1);
    EXPECT_NEAR(J.w.model.joints.penalty[0], p, 1e-12 * p);
    const double op = 2 * J.h0 * ft / p;
    EXPECT_NEAR(J.w.model.joints.o_p[0], op, 1e-12 * op);
    const double ot = J.w.model.joints.o_t[0];
    const double w = drive(J, [&](double l, double& o, double& s) { o = 1.05 * l * (op + ot); s = 0; }, 20000);
    std::printf("h0 %.4g mm, share %.2g: penalty %.4g Pa, work to failure %.4g J/m^2 (G = %.4g)\n", J.h0 * 1e3, share,
                p, w, kG1);
    EXPECT_NEAR(w / kG1, 1.0, 0.01) << "share " << share;
    EXPECT_NEAR(2.0 / 3.0 * ft * op / kG1, share, 1e-12) << "share " << share;
    EXPECT_TRUE(J.w.state.joints.failing[0]);
  }
}

// The Coulomb term (fracture.shear_friction = mu): a joint held in compression at sigma < 0
// (opening o < 0, sigma = 2 o f_t / o_p) and then slid reaches the shear traction
// f_s + mu |sigma| at the peak slip s_p (f_s + mu |sigma|) / f_s, and softens from there; its
// initial shear stiffness is unchanged. Oracle: that closed form, to the slide's resolution
// (2000 steps over 1.5 s_p: the largest sampled traction within 1e-6 of the peak, a parabola's
// top). Without the term (mu = 0) the same path peaks at f_s.
TEST(DiscreteCrack, CompressionRaisesTheShearStrengthByTheCoulombTerm) {
  const double mu = 0.5;
  for (double m : {0.0, mu}) {
    OneJoint J(fmt::format("[materials.glass.fracture]\ntensile_strength = {}\nshear_strength = {}\n"
                           "fracture_energy = {}\nshear_friction = {}\n", kFt, kFs, kG1, m));
    const double op = J.w.model.joints.o_p[0], sp = J.w.model.joints.s_p[0];
    const double o = -0.5 * op;              // sigma = -f_t = -45 MPa
    const double sigma = 2 * o * kFt / op;
    const double peak = kFs + m * std::abs(sigma), sp_c = sp * peak / kFs;
    double best = 0, best_s = 0, first = 0;
    for (int i = 1; i <= 2000; ++i) {
      const double s = 1.5 * sp_c * i / 2000;
      J.set_jump(o, s, 1e-9);
      J.evaluate(1e-9);
      double sg, ta;
      J.traction(sg, ta);
      if (i == 1) first = ta / s;
      if (ta > best) best = ta, best_s = s;
      if (i == 1) EXPECT_NEAR(sg, sigma, 1e-9 * kFt) << "mu " << m;
    }
    std::printf("mu %.2g: peak shear %.5g MPa at slip %.4g um (closed form %.5g MPa at %.4g um)\n", m, best * 1e-6,
                best_s * 1e6, peak * 1e-6, sp_c * 1e6);
    EXPECT_NEAR(best, peak, 1e-6 * peak) << "mu " << m;
    EXPECT_NEAR(best_s, sp_c, 1.5 * sp_c / 2000) << "mu " << m;
    // The initial stiffness: tau / s = (2 - r) f_s' / s_p' = (2 - r) f_s / s_p at r = 1.5 / 2000, the
    // same with and without the term (f_s' / s_p' = f_s / s_p = p / (2 h0)).
    EXPECT_NEAR(first, (2 - 1.5 / 2000) * kFs / sp, 1e-9 * first) << "mu " << m;
  }
}

// The lane paths (2, 4 and 8 lanes, as far as the CPU has them: a width it lacks runs the
// next narrower) against the one-joint path: the same results bit for bit. A jointed
// plate with random jumps up to twice the peak opening (so that a good share of the joints
// is past a peak, and groups of every mix occur; the left third a tenth of that, so that
// whole groups are before the peaks), random velocities and previous slot forces,
// a few damaged and a few broken joints; then again with an initial opening and slip
// (a residual stress); each without and with the Coulomb term (shear_friction 0.9, which
// leaves more joints in compression before the shear peak, so more of them in the lanes).
// Exact equality is the oracle: the lanes do the same operations in the same order, so any
// difference is a defect.
TEST(DiscreteCrack, LanesGiveTheOneJointResultsBitwise) {
  World w = world_from(plate_scene(0.03, 0.01, 0.001, 1e-3,
                                   "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n", 1.0));
  const auto& J = w.model.joints;
  const uint32_t nj = static_cast<uint32_t>(J.size());
  ASSERT_GT(nj, 500u);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double op = J.o_p[0];
  auto& S = w.state;
  for (std::size_t k = 0; k < S.nodes.x.size(); ++k) {
    // The left third moves little (all its joints before the peaks: whole groups of lanes).
    const double amp = S.nodes.x[k] < 0.01 ? 0.1 * op : op;
    S.nodes.x[k] += amp * u(rng);
    S.nodes.y[k] += amp * u(rng);
    S.nodes.vx[k] = u(rng);
    S.nodes.vy[k] = u(rng);
  }
  for (auto* f : {&S.slots.fx, &S.slots.fy})
    for (double& v : *f) v = 1e3 * u(rng);
  for (uint32_t j = 0; j < nj; j += 37) S.joints.dmax1[j] = 0.25;
  for (uint32_t j = 5; j < nj; j += 53) S.joints.broken[j] = 1;
  StepInfo info = StepInfo::fixed(w.model.dt);
  uint32_t undamaged_without = 0, undamaged_with = 0;
  for (int round = 0; round < 4; ++round) {
    const bool prestress = round >= 2;
    const double mu = round % 2 ? 0.9 : 0.0;
    for (double& m : w.model.crack.shear_friction) m = mu;
    if (prestress && w.model.joints.o0.empty()) {
      w.model.joints.o0.resize(nj);
      w.model.joints.s0.resize(nj);
      for (uint32_t j = 0; j < nj; ++j) {
        w.model.joints.o0[j] = 0.3 * op * u(rng);
        w.model.joints.s0[j] = 0.3 * op * u(rng);
      }
    }
    State one = S;
    discrete_crack(w.model, one, info, Lanes::one);
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
    };
    for (Lanes lanes : {Lanes::two, Lanes::four, Lanes::eight}) {
      const int width = lane_width(lanes);
      State many = S;
      discrete_crack(w.model, many, info, lanes);
      const std::string what =
          "prestress " + std::to_string(prestress) + ", mu " + std::to_string(mu) + ", lanes " + std::to_string(width);
      EXPECT_TRUE(same(many.slots.fx, one.slots.fx)) << what;
      EXPECT_TRUE(same(many.slots.fy, one.slots.fy)) << what;
      EXPECT_TRUE(same(many.joints.work, one.joints.work)) << what;
      EXPECT_TRUE(same(many.joints.dmax0, one.joints.dmax0) && same(many.joints.dmax1, one.joints.dmax1) &&
                  same(many.joints.dmax2, one.joints.dmax2))
          << what;
      EXPECT_TRUE(same(many.joints.failing, one.joints.failing)) << what;
    }
    // Both paths were taken: joints still undamaged (pairs of them go through the lanes) and
    // joints the step damaged (the one-joint path).
    uint32_t undamaged = 0, damaged = 0;
    for (uint32_t j = 0; j < nj; ++j) {
      if (S.joints.broken[j] || S.joints.dmax1[j] > 0) continue;
      const bool d = one.joints.dmax0[j] > 0 || one.joints.dmax1[j] > 0 || one.joints.dmax2[j] > 0;
      (d ? damaged : undamaged)++;
    }
    EXPECT_GT(undamaged, nj / 4) << "prestress " << prestress << " damaged " << damaged;
    EXPECT_GT(damaged, nj / 20) << "prestress " << prestress << " undamaged " << undamaged;
    if (!prestress) (mu > 0 ? undamaged_with : undamaged_without) = undamaged;
  }
  EXPECT_GT(undamaged_with, undamaged_without) << "the Coulomb term should keep some compressed joints before the peak";
}

// The softening factor z(D) kept per point with its D (JointState::softening) against z taken
// afresh at every evaluation (the kept values cleared before each): the same bits, tolerance 0.
// A jointed plate is opened at random up to twice the peak opening (damage grows), closed to
// a third of that (it holds), opened again (it grows further in part), and then some joints'
// damage is set from outside (the kept z must not be read for another D); on every pass, on
// sample and plain steps, the kept z is read at many points.
TEST(DiscreteCrack, SofteningKeptPerPointGivesTheComputedBits) {
  World w = world_from(plate_scene(0.03, 0.01, 0.001, 1e-3,
                                   "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n", 1.0));
  const auto& J = w.model.joints;
  const uint32_t nj = static_cast<uint32_t>(J.size());
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double op = J.o_p[0];
  const std::vector<double> x0 = w.state.nodes.x, y0 = w.state.nodes.y;
  std::vector<double> dx(x0.size()), dy(x0.size());
  for (std::size_t k = 0; k < x0.size(); ++k) dx[k] = op * u(rng), dy[k] = op * u(rng);
  State kept = w.state, fresh = w.state;
  auto same = [](const auto& a, const auto& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
  };
  uint64_t reads = 0;
  const double scales[] = {1.0, 1.0 / 3.0, 1.2, 1.2, 0.5};
  for (int pass = 0; pass < 5; ++pass) {
    for (State* s : {&kept, &fresh})
      for (std::size_t k = 0; k < x0.size(); ++k) {
        s->nodes.x[k] = x0[k] + scales[pass] * dx[k];
        s->nodes.y[k] = y0[k] + scales[pass] * dy[k];
      }
    if (pass == 3)  // damage written from outside: a kept z for the old D must not be read
      for (uint32_t j = 0; j < nj; j += 7)
        for (State* s : {&kept, &fresh}) s->joints.dmax2[j] = std::min(1.0, s->joints.dmax2[j] + 0.125);
    for (uint32_t j = 0; j < nj; ++j)
      for (int q = 0; q < 3; ++q) {
        const double D = (q == 0 ? kept.joints.dmax0 : q == 1 ? kept.joints.dmax1 : kept.joints.dmax2)[j];
        reads += D > 0 && kept.joints.softening[6 * j + 2 * q] == D;
      }
    StepInfo info = StepInfo::fixed(w.model.dt, 0, pass % 2 == 1);
    std::fill(fresh.joints.softening.begin(), fresh.joints.softening.end(), 0.0);
    discrete_crack(w.model, kept, info, Lanes::widest);
    discrete_crack(w.model, fresh, info, Lanes::widest);
    const std::string what = "pass " + std::to_string(pass);
    ASSERT_TRUE(same(kept.slots.fx, fresh.slots.fx) && same(kept.slots.fy, fresh.slots.fy)) << what;
    ASSERT_TRUE(same(kept.joints.work, fresh.joints.work) && same(kept.joints.stored, fresh.joints.stored)) << what;
    ASSERT_TRUE(same(kept.joints.dmax0, fresh.joints.dmax0) && same(kept.joints.dmax1, fresh.joints.dmax1) &&
                same(kept.joints.dmax2, fresh.joints.dmax2))
        << what;
    ASSERT_TRUE(same(kept.joints.failing, fresh.joints.failing)) << what;
  }
  EXPECT_GT(reads, nj) << "the kept softening was seldom read";
  std::printf("softening kept: %llu point evaluations read it (%u joints, 5 passes)\n", (unsigned long long)reads, nj);
}
