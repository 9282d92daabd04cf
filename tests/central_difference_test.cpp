// System central_difference (systems/integrator/central_difference.h): the variable-step
// scheme against the closed form of uniform acceleration, and the constrained nodes left to
// the supports system.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/run/clock.h"
#include "engine/run/schedule.h"
#include "systems/integrator/central_difference.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::plate_scene;
using testing::world_from;

// A free plate under gravity: uniform acceleration, so the elastic forces vanish (up to
// rounding) and the variable-step scheme must give the closed form of its discrete
// velocities v^{n+1/2} = v(t^{n+1/2}) with v(t) = v0 + g (t + dt0/2): x = x0 + v0 t +
// g (t^2/2 + dt0 t/2), exactly, since the midpoint rule integrates a linear v exactly. The
// constant-step form (dt^n for the velocity too) misses it by g (dt1 - dt0)/2 times the time
// left after each change: 5e-7 of the displacement here (measured with that form), far above
// the 1e-9 tolerance (the rounding of 1,200 steps is about 1e-13).
TEST(CentralDifference, VariableStepIsExactUnderUniformAcceleration) {
  std::string text = plate_scene(0.02, 0.01, 0.005, 1.0) + "[gravity]\nacceleration = [3.0, -9.81]\n";
  text.replace(text.find("mesh_size"), 0, "velocity = [0.5, 0.25]\n");
  World w = world_from(text);
  const Schedule schedule(w.model, 1);
  StepClock clock(w);
  const double dt0 = w.model.dt;
  const double steps[] = {0.5 * dt0, 0.8 * dt0, 0.3 * dt0};
  uint64_t n = 0;
  for (int phase = 0; phase < 4; ++phase) {
    if (phase > 0) clock.change(n, steps[phase - 1]);
    for (int k = 0; k < 300; ++k, ++n) {
      StepInfo info = clock.info(n);
      info.sample = false;
      schedule.step(w.model, w.state, info);
    }
  }
  const double t = clock.time(n);
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const double ux = 0.5 * t + 3.0 * (0.5 * t * t + 0.5 * dt0 * t);
    const double uy = 0.25 * t - 9.81 * (0.5 * t * t + 0.5 * dt0 * t);
    worst = std::max({worst, std::abs(w.state.nodes.x[k] - w.model.nodes.x0[k] - ux),
                      std::abs(w.state.nodes.y[k] - w.model.nodes.y0[k] - uy)});
    scale = std::max(scale, std::hypot(ux, uy));
  }
  EXPECT_LT(worst, 1e-9 * scale) << "t = " << t;
}

// A constrained node is the supports system's: the integrator neither moves it nor changes
// its velocity, whatever force it carries (exact).
TEST(CentralDifference, LeavesConstrainedNodesToTheSupports) {
  const std::string held = "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n";
  World w = world_from(plate_scene(0.02, 0.01, 0.005, 1.0, held));
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    w.state.nodes.fx[k] = 1e3 * static_cast<double>(k + 1);
    w.state.nodes.vx[k] = 0.25;
  }
  const State before = w.state;
  StepInfo info = StepInfo::fixed(w.model.dt);
  central_difference(w.model, w.state, info);
  std::size_t held_nodes = 0, moved = 0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    if (w.model.nodes.constrained[k]) {
      ++held_nodes;
      EXPECT_EQ(w.state.nodes.x[k], before.nodes.x[k]);
      EXPECT_EQ(w.state.nodes.vx[k], before.nodes.vx[k]);
    } else {
      moved += w.state.nodes.x[k] != before.nodes.x[k];
      // v^{1/2} = v + dt f / m, x = x + dt v^{1/2}, written out.
      const double v = 0.25 + info.dt * (w.state.nodes.fx[k] * w.model.nodes.inv_mass[k]);
      EXPECT_EQ(w.state.nodes.vx[k], v);
      EXPECT_EQ(w.state.nodes.x[k], before.nodes.x[k] + info.dt * v);
    }
  }
  EXPECT_GT(held_nodes, 1u);
  EXPECT_EQ(moved + held_nodes, w.model.nodes.size());
}

}  // namespace
}  // namespace shatter
