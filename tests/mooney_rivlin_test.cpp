// Mooney-Rivlin PVB: uniaxial tension against a closed form, small-strain moduli,
// objectivity, stability range, a dynamic stretch to 4, and tearing.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include <spdlog/fmt/fmt.h>

#include "engine/io/hdf5_file.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "engine/core/timestep.h"
#include "engine/core/step.h"
#include "systems/fracture_update/fracture_update.h"
#include "systems/gather/gather.h"
#include "systems/internal_force/mooney_rivlin.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

constexpr double kMu1 = 5.212e6, kMu2 = -3.264e6, kK = 20e6;

// The decoupled law written with Eigen 3 x 3 tensors (physics.md section 5).
Eigen::Matrix3d cauchy(const Eigen::Matrix3d& F) {
  const double J = F.determinant();
  const Eigen::Matrix3d Bb = std::pow(J, -2.0 / 3.0) * F * F.transpose();
  const double I1 = Bb.trace();
  const Eigen::Matrix3d T = (kMu1 + kMu2 * I1) * Bb - kMu2 * Bb * Bb;
  const Eigen::Matrix3d dev = T - T.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return dev / J + kK * (J - 1.0) * Eigen::Matrix3d::Identity();
}

// Uniaxial tension along x at stretch l: the lateral stretch q solves sigma_yy = 0 (plane
// strain: F = diag(l, q, 1); plane stress: diag(l, q, q), sigma_zz = sigma_yy = 0 by
// symmetry), by bisection on [0.9, 1.6] times the incompressible value (1/l or 1/sqrt(l)).
// With mu2 < 0, sigma_yy(q) also has a spurious root at strong lateral compression
// (q ~ 0.3): the bracket excludes it. Returns false when the bracket holds no root.
bool lateral_root(double l, bool plane_stress, double& q) {
  auto syy = [&](double qq) {
    Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
    f(0, 0) = l;
    f(1, 1) = qq;
    f(2, 2) = plane_stress ? qq : 1.0;
    return cauchy(f)(1, 1);
  };
  const double q0 = plane_stress ? 1.0 / std::sqrt(l) : 1.0 / l;
  double lo = 0.9 * q0, hi = 1.6 * q0;
  if (!(syy(lo) < 0 && syy(hi) > 0)) return false;
  for (int it = 0; it < 200; ++it) {
    q = 0.5 * (lo + hi);
    (syy(q) > 0 ? hi : lo) = q;
  }
  return true;
}

// The nominal stress P = J sigma_xx / l of that state.
double uniaxial(double l, bool plane_stress, double& q) {
  if (!lateral_root(l, plane_stress, q)) return NAN;
  Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
  f(0, 0) = l;
  f(1, 1) = q;
  f(2, 2) = plane_stress ? q : 1.0;
  return f.determinant() * cauchy(f)(0, 0) / l;
}

std::string pvb(const char* idealisation, double damping = 0.0, double failure = 0.0, double mu1 = kMu1,
                double mu2 = kMu2) {
  std::string s = fmt::format(
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nmu1 = {}\nmu2 = {}\nk1 = {}\n"
      "idealisation = \"{}\"\ndamping = {}\n",
      mu1, mu2, kK, idealisation, damping);
  if (failure > 0) s += fmt::format("failure_stress = {}\n", failure);
  return s;
}

std::string strip(const char* idealisation, double L, double H, double mesh, double end, const std::string& extra = "",
                  double damping = 0.0, double failure = 0.0, double mu1 = kMu1, double mu2 = kMu2) {
  return fmt::format("[time]\nend = {}\n", end) + pvb(idealisation, damping, failure, mu1, mu2) +
         fmt::format(
             "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = {}\n"
             "shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{}, {}] }}\n",
             mesh, L, H) +
         extra;
}

void deform(World& w, const Eigen::Matrix2d& F) {
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const Eigen::Vector2d x = F * Eigen::Vector2d(w.model.nodes.x0[k], w.model.nodes.y0[k]);
    w.state.nodes.x[k] = x(0);
    w.state.nodes.y[k] = x(1);
  }
}

void forces(World& w) {
  StepInfo info = StepInfo::fixed(w.model.dt, 0, true);
  mooney_rivlin(w.model, w.state, info);
  gather_forces(w.model, w.state);
}

class Uniaxial : public ::testing::TestWithParam<const char*> {};

}  // namespace

// Homogeneous uniaxial tension at stretch 1.1, 1.5, 2 and 3 (plane stress) or 2.5 (plane
// strain, see below): per element, and as the reaction on the right edge of a meshed strip
// over its reference height, the nominal stress equals the closed form within 0.5 %.
TEST_P(Uniaxial, NominalStressEqualsClosedForm) {
  const bool ps = std::string(GetParam()) == "plane_stress";
  World w = world_from(strip(GetParam(), 0.02, 0.005, 0.001, 1e-6));
  for (double l : {1.1, 1.5, 2.0, ps ? 3.0 : 2.5}) {
    double q;
    const double P = uniaxial(l, ps, q);
    Eigen::Matrix2d F;
    F << l, 0, 0, q;
    deform(w, F);
    std::fill(w.state.triangles.stretch3.begin(), w.state.triangles.stretch3.end(), 1.0);
    forces(w);
    for (std::size_t t = 0; t < w.model.triangles.size(); ++t) {
      const double J = l * q * w.state.triangles.stretch3[t];
      EXPECT_NEAR(J * w.state.triangles.sxx[t] / l / P, 1.0, 5e-3) << GetParam() << " stretch " << l;
      EXPECT_LT(std::abs(w.state.triangles.syy[t]), 1e-6 * std::abs(P)) << "lateral stress must vanish";
    }
    double reaction = 0;
    for (std::size_t k = 0; k < w.model.nodes.size(); ++k)
      if (w.model.nodes.x0[k] > 0.02 - 1e-9) reaction -= w.state.nodes.fx[k];
    EXPECT_NEAR(reaction / 0.005 / P, 1.0, 5e-3) << GetParam() << " strip at stretch " << l;
  }
}

INSTANTIATE_TEST_SUITE_P(Idealisations, Uniaxial, ::testing::Values("plane_strain", "plane_stress"));

// Plane-stress laws for the random checks of the solve's parts: the PVB law, one with
// mu2 < 0 (a second, falling root of sigma33 at compressed thickness) and a neo-Hookean one.
const mr::Params kThreeLaws[] = {{kMu1, kMu2, kK, true}, {kMu1, -0.4 * kMu1, kK, true}, {7.9310345e5, 0.0, 7.6666667e6, true}};

// Random in-plane deformation gradients (each component within 0.6 of the identity's) and
// thickness stretches in [0.3, 3], from a fixed seed.
struct RandomDeformation {
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u{-0.6, 0.6}, l{0.3, 3.0};
  explicit RandomDeformation(uint64_t seed) : rng(seed) {}
  void gradient(double f[4]) {
    f[0] = 1 + u(rng);
    f[1] = u(rng);
    f[2] = u(rng);
    f[3] = 1 + u(rng);
  }
  double stretch() { return l(rng); }
};

// sigma33 alone, as the plane-stress solve's slope and root check take it, is the bits of the
// full stress evaluation's sigma33 (tolerance 0: the same operations) over random deformations
// and thickness stretches, for the PVB law, mu2 < 0 and a neo-Hookean one.
TEST(MooneyRivlin, Sigma33AloneIsTheFullEvaluationsBits) {
  RandomDeformation r(5);
  for (const mr::Params& p : kThreeLaws)
    for (int i = 0; i < 5000; ++i) {
      double f[4];
      r.gradient(f);
      const double l3 = r.stretch();
      double s[3], s33, e;
      mr::stress_at(p, f, l3, s, s33, e);
      const double alone = mr::s33_at(p, f, l3);
      ASSERT_EQ(std::memcmp(&alone, &s33, sizeof s33), 0) << i << ": " << alone << " " << s33;
    }
}

// The analytic slope of sigma33 in the thickness stretch against the central difference
// quotient (h = 1e-5 l3; its truncation, h^2 times the third derivative, and its rounding,
// eps M / h, are both below 1e-6 of the scale |slope| + k1 + mu), for the three laws.
TEST(MooneyRivlin, Sigma33SlopeIsItsDifferenceQuotient) {
  RandomDeformation r(11);
  for (const mr::Params& p : kThreeLaws)
    for (int i = 0; i < 2000; ++i) {
      double f[4];
      r.gradient(f);
      if (!(f[0] * f[3] - f[1] * f[2] > 0.05)) continue;
      const double l3 = r.stretch(), h = 1e-5 * l3;
      const double fd = (mr::s33_at(p, f, l3 + h) - mr::s33_at(p, f, l3 - h)) / (2 * h);
      const double slope = mr::s33_slope(p, f, l3);
      ASSERT_NEAR(slope, fd, 1e-6 * (std::abs(fd) + p.k1 + std::abs(p.mu1) + std::abs(p.mu2))) << i;
    }
}

// The plane-stress root check (sigma33 rising through zero: s33_at(l3 + h) > s33_at(l3 - h),
// h = 1e-7 l3) is left to the analytic slope where it settles the answer. Where it does, the
// two evaluations compare as greater: at the roots the solve finds (the physical one, and
// for mu2 < 0 the spurious compressed one, where sigma33 falls), and at random thickness
// stretches, for the three laws. It settles most physical roots (98.5 % of these, over
// deformations up to 60 % in every component), so the evaluations are rarely taken; it never
// settles a falling root.
TEST(MooneyRivlin, RootCheckSettledBySlopeIsTheEvaluationsAnswer) {
  RandomDeformation r(13);
  int settled_roots = 0, roots = 0, falling = 0, settled_random = 0, random = 0;
  for (const mr::Params& p : kThreeLaws)
    for (int i = 0; i < 5000; ++i) {
      double f[4];
      r.gradient(f);
      const double J2 = f[0] * f[3] - f[1] * f[2];
      if (!(J2 > 0.05)) continue;
      double points[3] = {r.stretch(), 0, 0};
      int n = 1;
      double l3 = 1.0, s[3], s33, e;
      mr::stress(p, f, l3, s, s33, e);
      points[n++] = l3;
      // sigma33's zeros below the physical one: a falling root for mu2 < 0 (bisected on a sign change)
      double lo = 0.02 / std::sqrt(J2), hi = 0.5 / std::sqrt(J2);
      if (mr::s33_at(p, f, lo) > 0 && mr::s33_at(p, f, hi) < 0) {
        for (int k = 0; k < 200; ++k) {
          const double mid = 0.5 * (lo + hi);
          (mr::s33_at(p, f, mid) > 0 ? lo : hi) = mid;
        }
        points[n++] = lo;
        ++falling;
      }
      for (int k = 0; k < n; ++k) {
        const double x = points[k], h = 1e-7 * x;
        const bool by_evaluations = mr::s33_at(p, f, x + h) > mr::s33_at(p, f, x - h);
        const bool settled = mr::rise_settled_by_slope(p, f, x);
        if (settled) {
          ASSERT_TRUE(by_evaluations) << i << " l3 " << x;
        }
        if (k == 0) {
          ++random;
          settled_random += settled;
        } else if (k == 1) {
          ++roots;
          settled_roots += settled;
        } else {
          EXPECT_FALSE(settled) << "a falling root settled as rising: " << i;
        }
      }
    }
  EXPECT_GT(falling, 100) << "few falling roots tried";
  EXPECT_GT(settled_roots, 0.95 * roots) << "the slope seldom settles the check";
  std::printf("root check: %d of %d physical roots settled by the slope, %d of %d random stretches; %d falling roots\n",
              settled_roots, roots, settled_random, random, falling);
}

// With the seed's constants a homogeneous uniaxial plane-strain state exists only up to a
// stretch of about 2.62: there the physical lateral root of sigma_yy = 0 merges with the
// spurious one and both vanish. (This is the "about 2.65" of physics.md section 5; it is the
// existence limit of the uniaxial state, not where strong ellipticity is lost, see below.)
// Plane stress has its root at every stretch up to 4.
TEST(MooneyRivlin, UniaxialPlaneStrainStateEndsNear2p6) {
  double q;
  EXPECT_TRUE(lateral_root(2.55, false, q));
  EXPECT_FALSE(lateral_root(2.7, false, q));
  EXPECT_FALSE(lateral_root(3.0, false, q));
  for (double l : {2.0, 3.0, 4.0}) EXPECT_TRUE(lateral_root(l, true, q)) << l;
}

// Small strain: simple shear gives mu1 + mu2, plane-strain equibiaxial strain gives
// sigma = (2 K + 2 mu / 3) eps, so K is recovered; both within 0.5 %.
TEST(MooneyRivlin, SmallStrainModuli) {
  World w = world_from(strip("plane_strain", 0.01, 0.01, 0.005, 1e-6));
  const double g = 1e-6;
  Eigen::Matrix2d F;
  F << 1, g, 0, 1;
  deform(w, F);
  forces(w);
  EXPECT_NEAR(w.state.triangles.sxy[0] / g / (kMu1 + kMu2), 1.0, 5e-3);
  const double e = 1e-6;
  F << 1 + e, 0, 0, 1 + e;
  deform(w, F);
  forces(w);
  const double K = w.state.triangles.sxx[0] / (2 * e) - (kMu1 + kMu2) / 3.0;
  EXPECT_NEAR(K / kK, 1.0, 5e-3);
}

// Objectivity: a rigid rotation gives no stress, and a rotated deformation gives the
// rotated stress (relative 1e-9).
TEST(MooneyRivlin, Objectivity) {
  for (const char* id : {"plane_strain", "plane_stress"}) {
    World w = world_from(strip(id, 0.01, 0.01, 0.005, 1e-6));
    Eigen::Matrix2d U;
    U << 1.6, 0.3, 0.3, 0.8;
    deform(w, U);
    forces(w);
    Eigen::Matrix2d s;
    s << w.state.triangles.sxx[0], w.state.triangles.sxy[0], w.state.triangles.sxy[0], w.state.triangles.syy[0];
    const double th = 1.1;
    Eigen::Matrix2d R;
    R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    deform(w, R * U);
    forces(w);
    Eigen::Matrix2d s2;
    s2 << w.state.triangles.sxx[0], w.state.triangles.sxy[0], w.state.triangles.sxy[0], w.state.triangles.syy[0];
    EXPECT_LT((s2 - R * s * R.transpose()).norm() / s.norm(), 1e-9) << id;
    deform(w, R);
    forces(w);
    EXPECT_LT(std::abs(w.state.triangles.sxx[0]) + std::abs(w.state.triangles.sxy[0]), 1e-9 * (kMu1 + kMu2)) << id;
  }
}

// Stability range (physics.md section 5): with mu2 < 0 the fit loses strong ellipticity in
// plane stress at about 28 % uniaxial stretch; in plane strain it holds along the uniaxial
// states for as long as they exist (to about 2.6, tested above).
TEST(MooneyRivlin, StrongEllipticityRange) {
  auto elliptic = [](bool ps, double l) {
    double q;
    uniaxial(l, ps, q);
    const double f[4] = {l, 0, 0, q};
    return mr::strongly_elliptic({kMu1, kMu2, kK, ps}, f, ps ? q : 1.0);
  };
  EXPECT_TRUE(elliptic(true, 1.15));
  EXPECT_FALSE(elliptic(true, 1.41));
  for (double l : {1.5, 2.0, 2.4, 2.55}) EXPECT_TRUE(elliptic(false, l)) << l;
  // Locate the plane-stress limit by bisection: within 0.03 of a stretch of 1.28.
  double lo = 1.0, hi = 2.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (elliptic(true, mid) ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo, 1.28, 0.03);

}

// The build-time bounds that spare most triangles the numerical tangent (mr::elliptic_bounds)
// must agree with the test they stand for. Oracle: strongly_elliptic itself. Inside the
// bounds, at any rotation on either side, it holds (2,000 random gradients per law: the
// bounds are only used where this is so); and the bounds are not needlessly small: the
// square 1/0.9 times larger, just past the margin, holds a point where it fails. Plane stress must also sit inside the uniaxial
// limit of 1.28 found above. The rubber (neo-Hookean, the beam's) and a law unstable at rest
// (mu1 + mu2 < 0: bounds {1, 1}, nothing skipped) complete it.
TEST(MooneyRivlin, EllipticBoundsAgreeWithTheTangentTest) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto rot = [](double a, double m[4]) { m[0] = std::cos(a), m[1] = -std::sin(a), m[2] = std::sin(a), m[3] = std::cos(a); };
  auto gradient = [&](double l1, double l2, double f[4]) {  // R(a) diag(l1, l2) R(b)
    double ra[4], rb[4];
    rot(M_PI * unit(rng), ra);
    rot(M_PI * unit(rng), rb);
    const double d[4] = {ra[0] * l1, ra[1] * l2, ra[2] * l1, ra[3] * l2};
    f[0] = d[0] * rb[0] + d[1] * rb[2], f[1] = d[0] * rb[1] + d[1] * rb[3];
    f[2] = d[2] * rb[0] + d[3] * rb[2], f[3] = d[2] * rb[1] + d[3] * rb[3];
  };
  const mr::Params laws[] = {{kMu1, kMu2, kK, true}, {kMu1, kMu2, kK, false}, {7.9310345e5, 0.0, 7.6666667e6, true}};
  for (int li = 0; li < 3; ++li) {
    const mr::Params& p = laws[li];
    const mr::EllipticBounds b = mr::elliptic_bounds(p);
    const double r = 0.25 * std::log(b.cmax / b.cmin);  // half side of the square in log stretch
    ASSERT_GT(r, 0.05) << li;
    std::printf("law %d: elliptic for principal stretches in [%.4f, %.4f]\n", li, std::sqrt(b.cmin), std::sqrt(b.cmax));
    for (int i = 0; i < 2000; ++i) {
      double f[4];
      gradient(std::exp(0.999 * r * unit(rng)), std::exp(0.999 * r * unit(rng)), f);
      ASSERT_TRUE(mr::within_elliptic_bounds(f, b)) << li << " " << i;
      ASSERT_TRUE(mr::strongly_elliptic(p, f, p.plane_stress ? 1.0 / std::sqrt(f[0] * f[3] - f[1] * f[2]) : 1.0)) << li << " " << i;
    }
    double f[4];
    gradient(std::exp(1.01 * r), 1.0, f);
    EXPECT_FALSE(mr::within_elliptic_bounds(f, b)) << li;
    const double reflected[4] = {1, 0, 0, -1};
    EXPECT_FALSE(mr::within_elliptic_bounds(reflected, b)) << li;
    bool fails = false;
    const double R = 1.001 * r / 0.9;
    for (int k = 0; k < 400 && !fails; ++k) {  // the square's boundary, counterclockwise
      const double s = -R + 2 * R * (k % 100) / 100.0;
      const double u[4] = {s, R, -s, -R}, v[4] = {-R, s, R, -s};
      const double g[4] = {std::exp(u[k / 100]), 0, 0, std::exp(v[k / 100])};
      fails = !mr::strongly_elliptic(p, g, p.plane_stress ? std::exp(-0.5 * (u[k / 100] + v[k / 100])) : 1.0);
    }
    EXPECT_TRUE(fails) << li;
    if (li == 0) {
      EXPECT_LT(std::sqrt(b.cmax), 1.28);  // the PVB in plane stress
    }
  }
  const mr::EllipticBounds none = mr::elliptic_bounds({1e6, -2e6, kK, false});
  EXPECT_EQ(none.cmin, 1.0);
  EXPECT_EQ(none.cmax, 1.0);
}

// The system's count on a sample step against the numerical test itself, triangle by
// triangle: a plane-stress strip stretched to 1.12 x 0.95 with every node moved at random by
// up to 8 % of the mesh size, so that its triangles straddle the bounds (0.879-1.138): those
// inside skip the tangent, the others run it, and every flag must equal !strongly_elliptic
// of the triangle's own gradient. Both paths and both outcomes must occur.
TEST(MooneyRivlin, SampleStepFlagsWhatTheTangentTestFlags) {
  World w = shatter::testing::world_from(strip("plane_stress", 0.02, 0.01, 0.001, 1e-3));
  deform(w, (Eigen::Matrix2d() << 1.12, 0.0, 0.0, 0.95).finished());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-8e-5, 8e-5);
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    w.state.nodes.x[k] += jitter(rng);
    w.state.nodes.y[k] += jitter(rng);
  }
  forces(w);
  const auto& T = w.model.triangles;
  const auto& M = w.model.materials;
  const mr::Params p{M.mu1[0], M.mu2[0], M.k1[0], true};
  const mr::EllipticBounds b{M.elliptic_cmin[0], M.elliptic_cmax[0]};
  int inside = 0, unstable = 0;
  for (uint32_t t = 0; t < T.size(); ++t) {
    const double* x = w.state.nodes.x.data();
    const double* y = w.state.nodes.y.data();
    const double d00 = x[T.n1[t]] - x[T.n0[t]], d01 = x[T.n2[t]] - x[T.n0[t]];
    const double d10 = y[T.n1[t]] - y[T.n0[t]], d11 = y[T.n2[t]] - y[T.n0[t]];
    const double f[4] = {d00 * T.dm00[t] + d01 * T.dm10[t], d00 * T.dm01[t] + d01 * T.dm11[t],
                         d10 * T.dm00[t] + d11 * T.dm10[t], d10 * T.dm01[t] + d11 * T.dm11[t]};
    const bool flagged = !mr::strongly_elliptic(p, f, w.state.triangles.stretch3[t]);
    ASSERT_EQ(w.state.triangles.unstable[t] != 0, flagged) << t;
    inside += mr::within_elliptic_bounds(f, b);
    unstable += flagged;
  }
  std::printf("%zu triangles: %d inside the bounds, %d flagged\n", T.size(), inside, unstable);
  EXPECT_GT(inside, static_cast<int>(T.size()) / 10);
  EXPECT_LT(inside, static_cast<int>(T.size()) * 9 / 10);
  EXPECT_GT(unstable, 0);
}

namespace {
// A damped plane-strain strip (20 mm x 4 mm), clamped on the left and pulled on the right at
// 4 m/s until its length is four times the original. safety 0.1: the strip's elements thin
// to about a quarter of their height, and their stable step with them.
std::string stretch_to_four(double mu1, double mu2, double mesh = 0.001) {
  const double L = 0.02, v = 4.0, end = 3 * L / v;
  std::string s = strip("plane_strain", L, 0.004, mesh, end,
                        fmt::format("[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.004]\nfix = [\"x\", \"y\"]\n"
                                    "[[supports]]\nbody = \"strip\"\nmin = [{0}, 0.0]\nmax = [{0}, 0.004]\nvelocity = [{1}, 0.0]\n",
                                    L, v),
                        0.2, 0.0, mu1, mu2);
  s.replace(s.find("end = "), 0, "safety = 0.1\n");
  return s;
}
}  // namespace

// A PVB strip stretched dynamically to 4 in plane strain, with a Mooney-Rivlin fit that is
// stable there (mu2 = 0, the seed's small-strain shear modulus 1.948 MPa): every value stays
// finite, no element inverts, and the energy balance closes within 2 % of the external work.
TEST(MooneyRivlin, DynamicStretchToFourStaysFinite) {
  World w = world_from(stretch_to_four(1.948e6, 0.0));
  const double end = w.model.end_time;
  const uint64_t steps = static_cast<uint64_t>(end / w.model.dt) + 1;
  double worst_err = 0, min_j = 1e9, work = 0;
  bool finite = true;
  uint64_t unstable = 0;
  advance(w, steps, 2, 50, [&](const World& wd, double) {
    const auto& e = wd.state.energy;
    finite = finite && std::isfinite(e.kinetic) && std::isfinite(e.strain) && std::isfinite(e.dissipated_damping);
    const double err = wd.state.kinetic0 + e.external_work - (e.kinetic + e.strain + e.dissipated_damping);
    worst_err = std::max(worst_err, std::abs(err));
    work = e.external_work;
    unstable = std::max(unstable, e.unstable_elements);
    const auto& T = wd.model.triangles;
    const auto& X = wd.state.sample;
    for (std::size_t t = 0; t < T.size(); ++t) {
      const double a2 = (X.x[T.n1[t]] - X.x[T.n0[t]]) * (X.y[T.n2[t]] - X.y[T.n0[t]]) -
                        (X.x[T.n2[t]] - X.x[T.n0[t]]) * (X.y[T.n1[t]] - X.y[T.n0[t]]);
      min_j = std::min(min_j, a2 / (2 * T.area0[t]));
    }
  });
  double xmax = 0;
  for (double x : w.state.nodes.x) xmax = std::max(xmax, x);
  EXPECT_TRUE(finite);
  EXPECT_NEAR(xmax / 0.02, 4.0, 0.05);
  EXPECT_GT(min_j, 0.0) << "an element inverted";
  EXPECT_GT(work, 0);
  EXPECT_LT(worst_err / work, 0.02);
  EXPECT_EQ(unstable, 0u);
  EXPECT_TRUE(check_current_step(w.model, w.state).empty());
  std::printf("stretch 4 (mu2 = 0): balance error %.3g of W, smallest J %.3g\n", worst_err / work, min_j);
}

// The seed's fit (mu2 < 0) cannot be stretched to 4 in plane strain: its uniaxial state ends
// near 2.6. The engine must not give a silent wrong
// result: it counts the unstable elements and stops with a diagnosis naming the entity.
TEST(MooneyRivlin, SeedFitBeyondItsRangeIsDiagnosed) {
  World w = world_from(stretch_to_four(kMu1, kMu2, 0.002));
  RunOptions o;
  o.threads = 2;
  o.output = temp_path("shatter_mr_seed.h5");
  try {
    run_simulation(w, o, nullptr);
    // If it did finish, the instability must be on record.
    H5File f = H5File::open_read(o.output);
    const auto u = f.read_doubles("/series/counts/unstable_elements");
    EXPECT_GT(*std::max_element(u.begin(), u.end()), 0.0);
  } catch (const RuntimeFailure& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("node") != std::string::npos || what.find("triangle") != std::string::npos) << what;
    H5File f = H5File::open_read(o.output);
    const auto u = f.read_doubles("/series/counts/unstable_elements");
    ASSERT_FALSE(u.empty());
    EXPECT_GT(*std::max_element(u.begin(), u.end()), 0.0) << "the loss of stability was not counted before the stop";
    std::printf("seed fit stopped with: %s\n", what.c_str());
  }
}

// Tearing: the first step whose stress reaches the failure stress flags the element, the
// fracture update retires it in that same step, and it carries no stress afterwards.
TEST(MooneyRivlin, TearingWithinOneStepAndNoStressAfter) {
  const double fs = 4e6;
  const std::string extra =
      "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.004]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.02, 0.0]\nmax = [0.02, 0.004]\nvelocity = [4.0, 0.0]\n";
  World w = world_from(strip("plane_strain", 0.02, 0.004, 0.001, 1.0, extra, 0.0, fs));
  const Schedule schedule(w.model);
  int torn_step = -1;
  uint32_t torn = 0;
  for (int n = 0; n < 200000 && torn_step < 0; ++n) {
    StepInfo info = StepInfo::fixed(w.model.dt, n);
    schedule.step(w.model, w.state, info);
    w.state.step = n + 1;
    for (uint32_t t = 0; t < w.model.triangles.size(); ++t) {
      const auto& S = w.state.triangles;
      const double c = 0.5 * (S.sxx[t] + S.syy[t]), r = 0.5 * (S.sxx[t] - S.syy[t]);
      const bool over = c + std::sqrt(r * r + S.sxy[t] * S.sxy[t]) >= fs;  // in-plane check
      if (S.alive[t] == 0) {
        torn_step = n;
        torn = t;
        break;
      }
      // No element may exceed the in-plane threshold by more than one step's growth and survive.
      if (over) {
        EXPECT_TRUE(S.tearing[t]) << "element " << t << " over the threshold without being flagged";
      }
    }
  }
  ASSERT_GE(torn_step, 0) << "nothing tore";
  EXPECT_EQ(w.state.events.dead, w.state.events.tear_time.size());
  for (int k = 0; k < 20; ++k) {
    StepInfo info = StepInfo::fixed(w.model.dt, torn_step + 1 + k);
    schedule.step(w.model, w.state, info);
    EXPECT_EQ(w.state.triangles.sxx[torn], 0.0);
    for (int s = 0; s < 3; ++s) EXPECT_EQ(w.state.slots.fx[3 * torn + s], 0.0);
  }
}
