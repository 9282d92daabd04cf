// System sensors (systems/sensors/sensors.h): a sensor sits in the triangle that contains
// its point and reads the nearest of its nodes; it records that triangle's stress, its
// largest principal stress (the closed form of the 2 x 2 eigenvalue) and that node's velocity
// and acceleration, as the sample systems left them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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


// The low-pass against its continuous oracle: the step response of a second-order Butterworth
// of cutoff fc, 1 - e^{-w t / sqrt 2} (cos(w t / sqrt 2) + sin(w t / sqrt 2)), w = 2 pi fc.
// Sampled at fc dt = 0.01 the bilinear transform sees the step half a sample early (its
// trapezoidal rule), so the oracle is taken at t + dt / 2; what is left is the transform's
// frequency warping, of order (pi fc dt)^2 / 3 = 3.3e-4 (4.6e-4 measured); tolerance 1e-3.
// The DC gain is 1 (to 1e-12 after 10 periods), and at the cutoff itself (prewarped) the gain
// is 1/sqrt 2 (to 1e-3 of the amplitude, the transient decayed by then).
TEST(Sensors, ButterworthMatchesTheContinuousStepResponse) {
  const double fc = 1.0, dt = 0.01, w = 2 * M_PI * fc, a = w / std::sqrt(2.0);
  double m[4] = {NAN, NAN, NAN, NAN};
  EXPECT_EQ(butterworth2(0.0, fc, dt, m), 0.0);  // the first sample: at rest
  double worst = 0, y = 0;
  for (int n = 1; n <= 1000; ++n) {
    y = butterworth2(1.0, fc, dt, m);
    const double t = (n - 1) * dt + 0.5 * dt;
    worst = std::max(worst, std::abs(y - (1 - std::exp(-a * t) * (std::cos(a * t) + std::sin(a * t)))));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(y, 1.0, 1e-12);
  double s[4] = {NAN, NAN, NAN, NAN}, peak = 0;
  for (int n = 0; n < 4000; ++n) {
    const double out = butterworth2(std::sin(w * n * dt), fc, dt, s);
    if (n >= 3000) peak = std::max(peak, std::abs(out));
  }
  EXPECT_NEAR(peak, 1 / std::sqrt(2.0), 1e-3);
}

// A section across a whole free body measures the force that changes its momentum: a disc
// hitting a block, sampled every step, gives sum_n F^n dt = P^{N+1/2} - P^{-1/2} (the central
// difference's own update, to rounding: 1e-9 of the momentum). The disc's contact probes
// against the block and against every other body ("*") agree bit for bit (the block is the
// only other body), and during the impact the section force is that contact force (the disc
// has no other load), to 1e-9 of its peak.
TEST(Sensors, SectionForceOfAWholeBodyIsItsMomentumChange) {
  const std::string s =
      testing::contact_header(3e-5) + testing::disc_body("disc", 0.0, 0.0101, 0.01, 0.0, -5.0, 0.001) +
      "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [-0.02, -0.01], max = [0.02, 0.0] }\n"
      "[contact]\npairs = [ { between = [\"disc\", \"block\"] } ]\n"
      "[[probes]]\nname = \"pair\"\nbetween = [\"disc\", \"block\"]\n"
      "[[probes]]\nname = \"all\"\nbetween = [\"disc\", \"*\"]\n"
      "[[probes]]\nname = \"cell\"\nkind = \"section_force\"\nbody = \"disc\"\nabove = -1.0\ncutoff = 2e5\n";
  World w = testing::world_from(s);
  const auto& N = w.model.nodes;
  auto momentum = [&](const World& v) {
    double p = 0;
    for (uint32_t k = 0; k < N.size(); ++k)
      if (N.body[k] == 0) p += N.mass[k] * v.state.nodes.vy[k];
    return p;
  };
  const double p0 = momentum(w);
  double impulse = 0, peak = 0, worst = 0;
  std::size_t touching = 0;
  const auto& cols = sensor_columns(w.model.sensors);
  ASSERT_EQ(cols.size(), 4u);
  EXPECT_EQ(cols[1].path, "probes/cell/force_y");
  testing::advance(w, 4000, 1, 1, [&](const World& v, double) {
    const double f = v.state.sensor_values[1];
    impulse += v.model.dt * f;
    EXPECT_EQ(v.state.contact.probe_fy[0], v.state.contact.probe_fy[1]);
    EXPECT_EQ(v.state.contact.probe_fx[0], v.state.contact.probe_fx[1]);
    peak = std::max(peak, std::abs(f));
    worst = std::max(worst, std::abs(f - v.state.contact.probe_fy[0]));
    touching += v.state.contact.probe_fy[0] != 0;
  });
  ASSERT_GT(touching, 100u) << "the disc never hit the block";
  EXPECT_NEAR(impulse, momentum(w) - p0, 1e-9 * std::abs(p0));
  EXPECT_GT(momentum(w) - p0, 0.2 * std::abs(p0));  // the impact took a good part of the momentum
  EXPECT_LT(worst, 1e-9 * peak);
}

// At rest under gravity, a section carries the weight above it: a 20 x 40 mm block fixed
// along its base, section at mid-height, settles (damping beta = 1: the fundamental mode's
// amplitude decays by e^-15 over the run) to sum m g over the section's nodes, to 1e-4; the
// low-passed force settles to the same (its DC gain is 1).
TEST(Sensors, SectionCarriesTheWeightAboveItAtRest) {
  const std::string s = testing::plate_scene(
      0.02, 0.04, 0.002, 1e-3,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.02, 0.0]\nfix = [\"x\", \"y\"]\n"
      "[output]\nseries_every = 1e-6\n"
      "[gravity]\nacceleration = [0.0, -9.81]\n"
      "[[probes]]\nname = \"cut\"\nkind = \"section_force\"\nbody = \"plate\"\nabove = 0.02\ncutoff = 2e4\n",
      1.0);
  World w = testing::world_from(s);
  const auto& S = w.model.sensors;
  double weight = 0;
  for (uint32_t k = S.section_offsets[0]; k != S.section_offsets[1]; ++k)
    weight += w.model.nodes.mass[S.section_nodes[k]] * 9.81;
  EXPECT_GT(S.section_offsets[1], 10u);
  run_simulation(w, RunOptions{}, nullptr);
  const auto& v = w.state.sensor_values;
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v[1], weight, 1e-4 * weight);
  EXPECT_NEAR(v[3], weight, 1e-4 * weight);
  EXPECT_NEAR(v[0], 0.0, 1e-4 * weight);
}

// A section with no node above it, a cutoff above the series' Nyquist frequency and a
// contact probe's key on a section probe are refused, naming the key.
TEST(Sensors, BadSectionProbesNameTheKey) {
  const std::string base = testing::plate_scene(0.02, 0.04, 0.002, 1e-5, "[output]\nseries_every = 1e-6\n");
  struct Case {
    std::string probe, key;
  };
  for (const Case& c : std::vector<Case>{
           {"kind = \"section_force\"\nbody = \"plate\"\nabove = 0.05\n", "probes[0].above"},
           {"kind = \"section_force\"\nbody = \"plate\"\nabove = 0.0\ncutoff = 6e5\n", "probes[0].cutoff"},
           {"kind = \"section_force\"\nbody = \"plat\"\nabove = 0.0\n", "probes[0].body"},
           {"kind = \"section_force\"\nbody = \"plate\"\nabove = 0.0\nbetween = [\"plate\", \"plate\"]\n",
            "probes[0].between"}}) {
    try {
      testing::world_from(base + "[[probes]]\nname = \"p\"\n" + c.probe);
      ADD_FAILURE() << "accepted: " << c.probe;
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key, c.key) << e.what();
      EXPECT_GT(e.pos.line, 0) << e.what();
    }
  }
}

}  // namespace
}  // namespace shatter
