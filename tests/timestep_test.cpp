// Time step: the estimate against a closed form, stability at the estimate for 1e5 steps,
// and refusal of a hand-set step above it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <spdlog/fmt/fmt.h>

#include "engine/setup/scene.h"
#include "engine/core/timestep.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {
const std::string kClampAndKick =
    "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.02]\nfix = [\"x\", \"y\"]\n";

std::string kicked_plate(double safety, double damping) {
  std::string s = plate_scene(0.04, 0.02, 0.004, 1.0, kClampAndKick, damping);
  s.replace(s.find("mesh_size"), 0, "velocity = [0.3, -0.7]\n");
  s.replace(s.find("end = 1"), 0, fmt::format("safety = {:.17g}\n", safety));
  return s;
}

}  // namespace

// One undamped element: omega_max^2 is the largest eigenvalue of M^-1 K. For a right
// isosceles triangle of legs a under plane strain with nu = 0 (lambda = 0, mu = E/2) the
// stiffness eigenvalues are known in closed form; here we check the scaling law instead,
// which holds for any shape: dt = C a sqrt(rho/E) with C independent of a, and
// dt ~ 1/sqrt(E), dt ~ sqrt(rho). And with damping xi the step shrinks by sqrt(1+xi^2)-xi.
TEST(TimeStep, ElementEstimateScalesAsTheory) {
  const double X[3] = {0, 1e-3, 0}, Y[3] = {0, 0, 1e-3};
  const double X2[3] = {0, 2e-3, 0}, Y2[3] = {0, 0, 2e-3};
  const double lam = 20e9, mu = 30e9;
  const DtEstimate a = triangle_dt(X, Y, 2500, lam, mu, 0);
  const DtEstimate b = triangle_dt(X2, Y2, 2500, lam, mu, 0);
  const DtEstimate c = triangle_dt(X, Y, 4 * 2500, lam, mu, 0);
  const DtEstimate d = triangle_dt(X, Y, 2500, 4 * lam, 4 * mu, 0);
  EXPECT_NEAR(b.dt / a.dt, 2.0, 1e-12);
  EXPECT_NEAR(c.dt / a.dt, 2.0, 1e-12);
  EXPECT_NEAR(d.dt / a.dt, 0.5, 1e-12);
  const DtEstimate e = triangle_dt(X, Y, 2500, lam, mu, 5e3);
  EXPECT_GT(e.xi, 0);
  EXPECT_NEAR(e.dt, a.dt * (std::sqrt(1 + e.xi * e.xi) - e.xi), 1e-12 * a.dt);
  // Bound against the 1D rod: the element limit is below a / c_P (a triangle is stiffer
  // than a rod of its leg, the mass is lumped), here C = dt c_P / a must lie in (0.2, 1).
  const double cp = std::sqrt((lam + 2 * mu) / 2500);
  EXPECT_GT(a.dt * cp / 1e-3, 0.2);
  EXPECT_LT(a.dt * cp / 1e-3, 1.0);
}

// The reduced (3 x 3) form against the 6 x 6 element matrices: the same limit to rounding,
// on random triangles from equilateral to slivers (quality down to about 0.01), with and
// without damping and a joint term. The tolerance, 1e-9 relative, is what the two
// eigenvalue solvers leave on these conditionings (the 6 x 6 is iterative, the 3 x 3 closed
// form); the step check compares against dt with a safety margin of 20 %.
TEST(TimeStep, ReducedElementLimitEqualsTheFullOne) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double lam = 19.4e9, mu = 29.2e9, rho = 2500;
  int slivers = 0;
  for (int i = 0; i < 500; ++i) {
    const double X[3] = {0, 1e-3, u(rng) * 1e-3};
    const double Y[3] = {0, 0, (0.01 + u(rng)) * 1e-3};
    const double ks = i % 3 == 0 ? 0.0 : 2 * 1e-3 * std::sqrt(70e9 * rho) * u(rng);
    const double extra = i % 2 ? 0.0 : 1e16 * u(rng);
    const DtEstimate a = triangle_dt(X, Y, rho, lam, mu, ks, extra);
    const DtEstimate b = triangle_dt_reduced(X, Y, rho, lam, mu, ks, extra);
    EXPECT_NEAR(b.dt, a.dt, 1e-9 * a.dt) << "triangle " << i;
    EXPECT_NEAR(b.xi, a.xi, 1e-9 * (1 + a.xi)) << "triangle " << i;
    slivers += Y[2] < 0.1e-3;
  }
  EXPECT_GT(slivers, 20);
}

// The step check's cheap bound is a lower bound on the element limit (it may only clear a
// triangle whose limit is at least the step) for any shape, damping and joint term, and it is
// tighter than the trace bound it replaced: the median bound is within 10 % of the limit for
// shapes from equilateral to slivers (measured 0.97; the trace bound, written out here: 0.66).
TEST(TimeStep, CheapBoundIsALowerBoundAndTight) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double lam = 19.4e9, mu = 29.2e9, rho = 2500;
  std::vector<double> ratio, trace_ratio;
  for (int i = 0; i < 2000; ++i) {
    const double X[3] = {0, 1e-3, (u(rng) - 0.25) * 1.5e-3};
    const double Y[3] = {0, 0, (0.02 + u(rng)) * 1e-3};
    const double ks = i % 3 == 0 ? 0.0 : 2 * 1e-3 * std::sqrt(70e9 * rho) * u(rng);
    const double extra = i % 2 ? 0.0 : 1e15 * u(rng);
    const double exact = triangle_dt_reduced(X, Y, rho, lam, mu, ks, extra).dt;
    const double bound = triangle_dt_bound(X, Y, rho, lam, mu, ks, extra);
    ASSERT_LE(bound, exact) << "triangle " << i;
    ratio.push_back(bound / exact);
    // The trace bound: tr(M^-1 K) = (A/m) (lambda + 3 mu) sum |grad N|^2, tr(M^-1 C) = (A/m) 1.5 k_s sum |grad N|^2.
    const double a2 = X[1] * Y[2] - X[2] * Y[1];
    double g2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double ex = X[(k + 2) % 3] - X[(k + 1) % 3], ey = Y[(k + 2) % 3] - Y[(k + 1) % 3];
      g2 += (ex * ex + ey * ey) / (a2 * a2);
    }
    const double w = std::sqrt(3 / rho * (lam + 3 * mu) * g2 + extra), xi = 3 / rho * 1.5 * ks * g2 / (2 * w);
    trace_ratio.push_back(2 / w * (std::sqrt(1 + xi * xi) - xi) / exact);
  }
  std::sort(ratio.begin(), ratio.end());
  std::sort(trace_ratio.begin(), trace_ratio.end());
  std::printf("bound / limit: median %.3f, 10 %% %.3f; trace bound / limit: median %.3f\n", ratio[1000], ratio[200],
              trace_ratio[1000]);
  EXPECT_GT(ratio[1000], 0.9);
  EXPECT_GT(ratio[1000], trace_ratio[1000] + 0.05);
}

// At the estimate itself (safety 1), 1e5 steps stay bounded: energy never exceeds its
// value after the first step by more than 1 % (undamped), or grows at all (damped beta 1).
TEST(TimeStep, StableAtTheEstimateFor1e5Steps) {
  World w = world_from(kicked_plate(1.0, 0.0));
  EXPECT_DOUBLE_EQ(w.model.dt, w.model.dt_stable);
  EXPECT_LT(energy_growth(w, 100000, 100), 1.01);
  World d = world_from(kicked_plate(1.0, 1.0));
  EXPECT_LT(energy_growth(d, 100000, 100), 1.0 + 1e-9);
}

// The estimate is not wildly conservative: well above it the scheme blows up. (The
// element bound is above the mesh's true limit; at 2.5 x the estimate the run diverges.)
TEST(TimeStep, AboveTheEstimateDiverges) {
  World w = world_from(kicked_plate(1.0, 0.0));
  w.model.dt = 2.5 * w.model.dt_stable;  // bypasses the scene check on purpose
  EXPECT_GT(energy_growth(w, 20000, 100), 1e3);
}

// A hand-set dt above the estimate is refused, naming time.dt and the estimate.
TEST(TimeStep, HandSetStepAboveEstimateIsRefused) {
  World ok = world_from(kicked_plate(1.0, 0.0));
  const double est = ok.model.dt_stable;
  std::string s = kicked_plate(1.0, 0.0);
  s.replace(s.find("safety"), 0, fmt::format("dt = {:.17g}\n", 1.5 * est));
  try {
    world_from(s);
    FAIL() << "a step above the estimate was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "time.dt");
    EXPECT_GT(e.pos.line, 0);
    EXPECT_NE(std::string(e.what()).find("exceeds the estimated stable step"), std::string::npos) << e.what();
  }
  std::string s2 = kicked_plate(1.0, 0.0);
  s2.replace(s2.find("safety"), 0, fmt::format("dt = {:.17g}\n", 0.5 * est));
  EXPECT_NO_THROW(world_from(s2));
}
