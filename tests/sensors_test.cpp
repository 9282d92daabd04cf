// System sensors (systems/sensors/sensors.h): a sensor sits in the triangle that contains
// its point and reads the nearest of its nodes; it records that triangle's stress, its
// largest principal stress (the closed form of the 2 x 2 eigenvalue) and that node's velocity
// and acceleration, as the sample systems left them.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/run/simulation.h"
#include "systems/sensors/sensors.h"
#include "tests/builders.h"

namespace shatter {
namespace {

TEST(Sensors, ReadTheirTriangleAndNearestNode) {
  const std::string text = testing::plate_scene(
      0.04, 0.01, 0.002, 3e-6,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.04, 0.0]\nmax = [0.04, 0.01]\nvelocity = [1.0, -0.5]\n"
      "[[sensors]]\nname = \"a\"\npoint = [0.0213, 0.0047]\nquantities = [\"stress\", \"max_principal_stress\", "
      "\"velocity\", \"acceleration\"]\n"
      "[[sensors]]\nname = \"b\"\npoint = [0.0371, 0.0091]\nquantities = [\"velocity\"]\n");
  World w = testing::world_from(text);
  run_simulation(w, RunOptions{}, nullptr);
  const Model& M = w.model;
  const auto& T = M.triangles;
  const auto& v = w.state.sensor_values;
  ASSERT_EQ(v.size(), 3u + 1 + 2 + 2 + 2);
  for (std::size_t i = 0; i < M.sensors.size(); ++i) {
    const uint32_t t = M.sensors.triangle[i];
    const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
    const double px = M.sensors.px[i], py = M.sensors.py[i];
    // Inside the reference triangle: the three signed sub-areas are positive.
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = n[e], b = n[(e + 1) % 3];
      const double s = (M.nodes.x0[b] - M.nodes.x0[a]) * (py - M.nodes.y0[a]) -
                       (M.nodes.y0[b] - M.nodes.y0[a]) * (px - M.nodes.x0[a]);
      EXPECT_GT(s, 0) << "sensor " << i << " edge " << e;
    }
    double best = INFINITY;
    for (uint32_t k : n) best = std::min(best, std::hypot(M.nodes.x0[k] - px, M.nodes.y0[k] - py));
    const uint32_t k = M.sensors.node[i];
    EXPECT_EQ(std::hypot(M.nodes.x0[k] - px, M.nodes.y0[k] - py), best);
  }
  const uint32_t t = M.sensors.triangle[0], k = M.sensors.node[0], kb = M.sensors.node[1];
  const auto& S = w.state.triangles;
  const auto& P = w.state.sample;
  EXPECT_EQ(v[0], S.sxx[t]);
  EXPECT_EQ(v[1], S.syy[t]);
  EXPECT_EQ(v[2], S.sxy[t]);
  const double c = 0.5 * (S.sxx[t] + S.syy[t]), d = 0.5 * (S.sxx[t] - S.syy[t]);
  EXPECT_DOUBLE_EQ(v[3], c + std::sqrt(d * d + S.sxy[t] * S.sxy[t]));
  EXPECT_NE(v[3], 0.0);  // the plate is loaded
  EXPECT_EQ(v[4], P.vx[k]);
  EXPECT_EQ(v[5], P.vy[k]);
  EXPECT_EQ(v[6], P.ax[k]);
  EXPECT_EQ(v[7], P.ay[k]);
  EXPECT_EQ(v[8], P.vx[kb]);
  EXPECT_EQ(v[9], P.vy[kb]);
  EXPECT_DOUBLE_EQ(max_principal(3.0, 1.0, 0.0), 3.0);
  EXPECT_DOUBLE_EQ(max_principal(0.0, 0.0, 2.0), 2.0);  // pure shear: +-|sxy|
}

}  // namespace
}  // namespace shatter
