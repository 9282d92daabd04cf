// System supports (systems/supports/supports.h): a fixed node never moves, a driven node
// moves at its prescribed velocity until `until` and is free after it, `directions` drives
// only the components named, and the work the supports do closes the energy balance.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/run/simulation.h"
#include "tests/builders.h"

namespace shatter {
namespace {

// A 40 x 10 mm undamped glass plate: the left edge fixed, the right edge pulled along x at
// 2 m/s for 5 us (its y left free by `directions`), then free; run to 10 us.
std::string pulled_plate() {
  return testing::plate_scene(
      0.04, 0.01, 0.0025, 1e-5,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.04, 0.0]\nmax = [0.04, 0.01]\nvelocity = [2.0, 0.0]\n"
      "directions = [\"x\"]\nuntil = 5e-6\n"
      "[output]\nseries_every = 1e-7\n");
}

TEST(Supports, FixedHeldDrivenAtItsVelocityUntilReleased) {
  World w = testing::world_from(pulled_plate());
  const Model& M = w.model;
  // Stop just before the release: the driven nodes are where the velocity took them.
  const uint64_t release = static_cast<uint64_t>(std::floor(5e-6 / M.dt));
  RunOptions o;
  o.stop_after_step = release;
  run_simulation(w, o, nullptr);
  const double t = static_cast<double>(release) * M.dt;
  std::size_t fixed = 0, driven = 0, y_moved = 0;
  for (std::size_t k = 0; k < M.nodes.size(); ++k) {
    if (M.nodes.x0[k] == 0.0) {
      ++fixed;
      EXPECT_EQ(w.state.nodes.x[k], 0.0);
      EXPECT_EQ(w.state.nodes.y[k], M.nodes.y0[k]);
    } else if (M.nodes.x0[k] == 0.04) {
      ++driven;
      EXPECT_EQ(w.state.nodes.vx[k], 2.0);
      EXPECT_NEAR(w.state.nodes.x[k], 0.04 + 2.0 * t, 1e-15 * static_cast<double>(release));  // rounding per step
      y_moved += w.state.nodes.y[k] != M.nodes.y0[k];  // y is free: the plate's contraction moves it
    }
  }
  EXPECT_GT(fixed, 2u);
  EXPECT_GT(driven, 2u);
  EXPECT_GT(y_moved, 0u) << "directions = [\"x\"] should leave y free";
  // After the release the driven nodes are free: their velocity leaves 2 m/s.
  World v = testing::world_from(pulled_plate());
  run_simulation(v, RunOptions{}, nullptr);
  std::size_t changed = 0;
  for (std::size_t k = 0; k < M.nodes.size(); ++k)
    if (M.nodes.x0[k] == 0.04) changed += v.state.nodes.vx[k] != 2.0;
  EXPECT_EQ(changed, driven);
}

TEST(Supports, TheirWorkClosesTheEnergyBalance) {
  // Undamped and elastic: what the driven edge puts in is kinetic plus strain energy. The
  // supports' work is taken with the scheme's own velocities, so the balance closes to about
  // rounding (measured 8.1e-8 of the work); 1e-6 leaves a margin of ten.
  World w = testing::world_from(pulled_plate());
  run_simulation(w, RunOptions{}, nullptr);
  const EnergyTotals& e = w.state.energy;
  ASSERT_GT(e.external_work, 0.0);
  const double balance = e.external_work - (e.kinetic + e.strain);
  std::printf("supports: work %.6g J/m, kinetic %.6g, strain %.6g, balance %.3g of the work\n", e.external_work,
              e.kinetic, e.strain, balance / e.external_work);
  EXPECT_LT(std::abs(balance), 1e-6 * e.external_work);
}

}  // namespace
}  // namespace shatter
