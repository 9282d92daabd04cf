// System energy (systems/energy/energy.h): its totals are the sums of their columns, taken
// by a deterministic reduction whose bits do not depend on the thread count and whose value
// is within the rounding of n terms of the exact sum.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <random>

#include "engine/run/simulation.h"
#include "systems/energy/energy.h"
#include "tests/builders.h"

namespace shatter {
namespace {

TEST(Energy, DeterministicSumIsOrderFixedAndAccurate) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(1'000'003);
  double scale = 0;
  for (double& x : v) {
    x = u(rng) * std::pow(10.0, 4 * u(rng));
    scale += std::abs(x);
  }
  double one = 0, two = 0;
  tbb::task_arena(1).execute([&] { one = deterministic_sum(v); });
  tbb::task_arena(2).execute([&] { two = deterministic_sum(v); });
  EXPECT_EQ(one, two);
  long double exact = 0;
  for (double x : v) exact += x;
  // A pairwise-blocked sum errs by at most about n eps of the sum of magnitudes.
  EXPECT_LT(std::abs(static_cast<double>(exact) - one), 1e6 * 2.3e-16 * scale);
}

TEST(Energy, TotalsAreTheSumsOfTheirColumns) {
  World w = testing::world_from(testing::plate_scene(
      0.04, 0.01, 0.002, 2e-6,
      "[[supports]]\nbody = \"plate\"\nmin = [0.04, 0.0]\nmax = [0.04, 0.01]\nvelocity = [1.0, 0.0]\n", 0.3));
  run_simulation(w, RunOptions{}, nullptr);
  const State& S = w.state;
  auto sum = [](const std::vector<double>& c) {
    long double s = 0;
    for (double x : c) s += x;
    return static_cast<double>(s);
  };
  const EnergyTotals& e = S.energy;
  EXPECT_NEAR(e.kinetic, sum(S.sample.kinetic), 1e-12 * std::abs(e.kinetic));
  EXPECT_NEAR(e.strain, sum(S.triangles.strain_energy), 1e-12 * std::abs(e.strain));
  EXPECT_NEAR(e.dissipated_damping, sum(S.triangles.damping_dissipated), 1e-12 * std::abs(e.dissipated_damping));
  EXPECT_NEAR(e.external_work, sum(S.supports.work_at_sample), 1e-12 * std::abs(e.external_work));
  EXPECT_GT(e.kinetic, 0);
  EXPECT_GT(e.strain, 0);
  EXPECT_GT(e.dissipated_damping, 0);
  // The kinetic energy of the scheme: m v^{n-1/2} . v^{n+1/2} / 2 per node (central_difference.h).
  double ke = 0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) ke += S.sample.kinetic[k];
  EXPECT_NEAR(ke, e.kinetic, 1e-12 * e.kinetic);
}

}  // namespace
}  // namespace shatter
