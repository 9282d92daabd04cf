// The assembled mesh's stable step (engine/core/assembled_step.h): the energy condition it
// rests on against the damped mode's closed form and random systems, and on a jointed, damped
// glass plate the run stable at the measured limit and divergent 10 % above it, where the
// element estimate is well below.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <spdlog/fmt/fmt.h>
#include <tbb/task_arena.h>

#include "engine/setup/scene.h"
#include "engine/core/timestep.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

// The largest dt with lambda_max(M^-1/2 (dt^2/4 K + dt/2 C) M^-1/2) <= 1, by bisection.
double energy_condition_dt(const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, const Eigen::VectorXd& m) {
  const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
  auto lam = [&](double dt) {
    const Eigen::MatrixXd G = s.asDiagonal() * (0.25 * dt * dt * K + 0.5 * dt * C) * s.asDiagonal();
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  };
  double lo = 0, hi = 1;
  while (lam(hi) < 1) hi *= 2;
  for (int i = 0; i < 80; ++i) (lam(0.5 * (lo + hi)) < 1 ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

// Spectral radius of one central-difference step with the damping at v^{n-1/2}:
// v+ = v - dt M^-1 (K x + C v), x+ = x + dt v+.
double step_radius(const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, const Eigen::VectorXd& m, double dt) {
  const Eigen::Index n = m.size();
  const Eigen::MatrixXd Mi = m.cwiseInverse().asDiagonal(), I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd G(2 * n, 2 * n);
  G.bottomLeftCorner(n, n) = -dt * Mi * K;
  G.bottomRightCorner(n, n) = I - dt * Mi * C;
  G.topLeftCorner(n, n) = I + dt * G.bottomLeftCorner(n, n);
  G.topRightCorner(n, n) = dt * G.bottomRightCorner(n, n);
  return G.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

// For one mode (m, k, c) the condition gives the damped limit 2/omega (sqrt(1 + xi^2) - xi),
// xi = c / (2 m omega), to the bisection's 1e-12; on random systems (2-6 degrees of freedom,
// K and C positive semi-definite, C of any rank) one step's spectral radius at that dt is at
// most 1 (to 1e-7: the eigenvalues of a defective pair at radius 1 carry the square root of
// rounding).
TEST(AssembledStep, EnergyConditionIsTheDampedLimitAndHoldsOnRandomSystems) {
  for (double xi : {0.0, 0.3, 0.61, 1.0, 2.0}) {
    const double w = 3.0, m = 2.0;
    Eigen::MatrixXd K(1, 1), C(1, 1);
    K << m * w * w;
    C << 2 * xi * m * w;
    const double dt = energy_condition_dt(K, C, Eigen::VectorXd::Constant(1, m));
    EXPECT_NEAR(dt, 2 / w * (std::sqrt(1 + xi * xi) - xi), 1e-12) << "xi " << xi;
  }
  std::mt19937_64 g(3);
  std::normal_distribution<double> z(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 2 + trial % 5, r = 1 + trial % n;
    Eigen::MatrixXd a(n, n), b(n, r);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = z(g);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < r; ++j) b(i, j) = z(g);
    const Eigen::MatrixXd K = a * a.transpose(), C = (trial % 3) * b * b.transpose();
    Eigen::VectorXd m(n);
    for (int i = 0; i < n; ++i) m(i) = 0.5 + std::abs(z(g));
    worst = std::max(worst, step_radius(K, C, m, energy_condition_dt(K, C, m)));
  }
  EXPECT_LT(worst, 1 + 1e-7);
}

// On the jointed, damped plate the measured limit is 1.12 times the element estimate (which
// adds the joints' rows to the element's frequency and pairs that with the element's damping);
// 2e4 steps at the limit itself (safety 1) do not gain energy, 2e4 steps at 1.1 times it
// diverge: the measurement is within 10 % of the mesh's limit. At the start the run's check
// of the current shapes passes at the measured step.
TEST(AssembledStep, JointedDampedPlateIsStableAtTheMeasuredLimitAndNotTenPerCentAbove) {
  const World element = world_from(jointed_damped_plate("element"));
  World w = world_from(jointed_damped_plate("assembled"));
  EXPECT_GT(w.model.dt_stable, 1.1 * element.model.dt_stable);  // 1.122 measured
  EXPECT_EQ(w.report.assembled.dt, w.model.dt_stable);
  EXPECT_LT(w.report.assembled.uncertainty, 1e-4);
  EXPECT_EQ(check_current_step(w.model, w.state), "");
  std::printf("element estimate %.4g s, assembled %.4g s (undamped %.4g s, %d iterations)\n",
              element.model.dt_stable, w.model.dt_stable, w.report.assembled.undamped, w.report.assembled.iterations);
  shake(w);
  EXPECT_LT(abs_energy_growth(w, 20000), 1.0 + 1e-9);
  World above = world_from(jointed_damped_plate("assembled"));
  shake(above);
  above.model.dt = 1.1 * above.model.dt_stable;  // bypasses the scene check on purpose
  EXPECT_GT(abs_energy_growth(above, 20000), 1e3);
}

// The measurement is the same bits on 1 and 2 threads (its products are summed row by row in a
// fixed order).
TEST(AssembledStep, SameStepOnOneAndTwoThreads) {
  double dt[2];
  for (int k = 0; k < 2; ++k) {
    tbb::task_arena arena(k + 1);
    arena.execute([&] { dt[k] = world_from(jointed_damped_plate("assembled")).model.dt_stable; });
  }
  EXPECT_EQ(std::memcmp(&dt[0], &dt[1], sizeof(double)), 0) << dt[0] << " " << dt[1];
}

// A step bound other than the two is refused, naming the key.
TEST(AssembledStep, UnknownStepBoundIsRefusedNamingTheKey) {
  try {
    world_from(jointed_damped_plate("patch"));
    FAIL() << "an unknown step bound was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "time.step_bound");
    EXPECT_GT(e.pos.line, 0);
  }
}
