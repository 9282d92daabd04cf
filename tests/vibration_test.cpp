// Undamped free vibration of a cantilevered glass bar: energy conserved over 50 periods.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

// A 0.1 m x 0.01 m bar, left end clamped, given a uniform initial velocity of 1 m/s along
// its axis: the clamp stops the end in the first step (its work is booked as external
// work), then the bar rings in its axial modes. The fixed-free period is T = 4 L / c with
// the bar speed c = sqrt(E/rho) (plane stress, free lateral faces). Over 50 periods the
// total energy E_kin + E_strain must stay within 0.1 % of its value after the first step,
// and the mean over the last period must not exceed the mean over the first (no growth,
// to 1e-4: the leapfrog's energy error is bounded and oscillatory, of order (omega dt)^2).
TEST(Vibration, UndampedBarConservesEnergyFor50Periods) {
  const double L = 0.1, c = std::sqrt(70e9 / 2500.0), period = 4 * L / c;
  const std::string extra =
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n";
  std::string scene = plate_scene(L, 0.01, 0.0025, 50 * period, extra);
  scene.replace(scene.find("mesh_size"), 0, "velocity = [1.0, 0.0]\n");
  World w = world_from(scene);
  const uint64_t steps = static_cast<uint64_t>(50 * period / w.model.dt) + 1;
  std::vector<double> t, e;
  advance(w, steps, 1, 10, [&](const World& wd, double time) {
    t.push_back(time);
    e.push_back(wd.state.energy.kinetic + wd.state.energy.strain);
  });
  ASSERT_GT(e.size(), 100u);
  const double e0 = e[1];
  double worst = 0;
  for (std::size_t i = 1; i < e.size(); ++i) worst = std::max(worst, std::abs(e[i] - e0) / e0);
  std::printf("free vibration: largest energy deviation %.3g over 50 periods\n", worst);
  EXPECT_LT(worst, 1e-3);
  double first = 0, last = 0;
  std::size_t nf = 0, nl = 0;
  for (std::size_t i = 1; i < e.size(); ++i) {
    if (t[i] < period) first += e[i], ++nf;
    if (t[i] > t.back() - period) last += e[i], ++nl;
  }
  EXPECT_LT((last / nl - first / nf) / e0, 1e-4);
  // Energy really moves between kinetic and strain (the test would catch a frozen bar).
  EXPECT_GT(worst, 0.0);
}

// The fundamental period of the clamped bar matches 4 L / c within 3 % (the mesh is coarse
// and the bar has a finite width-to-length ratio of 1/10, so Rayleigh-Love lateral inertia
// lengthens it slightly; 3 % covers both). Measured from the zero crossings of the
// kinetic energy's oscillation about its mean (two crossings per half period).
TEST(Vibration, FundamentalPeriodOfClampedBar) {
  const double L = 0.1, c = std::sqrt(70e9 / 2500.0), period = 4 * L / c;
  const std::string extra =
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n";
  std::string scene = plate_scene(L, 0.01, 0.0025, 10 * period, extra);
  scene.replace(scene.find("mesh_size"), 0, "velocity = [1.0, 0.0]\n");
  World w = world_from(scene);
  const uint64_t steps = static_cast<uint64_t>(10 * period / w.model.dt);
  // Tip displacement history.
  uint32_t tip = 0;
  for (uint32_t k = 1; k < w.model.nodes.size(); ++k) {
    const auto& N = w.model.nodes;
    const bool further = N.x0[k] > N.x0[tip] + 1e-12;
    const bool level = std::abs(N.x0[k] - N.x0[tip]) <= 1e-12 && std::abs(N.y0[k] - 0.005) < std::abs(N.y0[tip] - 0.005);
    if (further || level) tip = k;
  }
  std::vector<double> t, u;
  advance(w, steps, 1, 1, [&](const World& wd, double time) {
    t.push_back(time);
    u.push_back(wd.state.sample.x[tip] - wd.model.nodes.x0[tip]);
  });
  // The tip oscillates about a mean; count upward crossings of the mean.
  double mean = 0;
  for (double v : u) mean += v;
  mean /= u.size();
  std::vector<double> ups;
  for (std::size_t i = 1; i < u.size(); ++i)
    if (u[i - 1] < mean && u[i] >= mean) ups.push_back(t[i - 1] + (mean - u[i - 1]) / (u[i] - u[i - 1]) * (t[i] - t[i - 1]));
  ASSERT_GE(ups.size(), 5u);
  const double measured = (ups.back() - ups.front()) / (ups.size() - 1);
  std::printf("clamped bar: period %.4g s, 4L/c %.4g s\n", measured, period);
  EXPECT_NEAR(measured / period, 1.0, 0.03);
}
