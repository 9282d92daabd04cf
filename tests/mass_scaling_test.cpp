// Selective mass scaling (engine/setup/mass_scaling.h): the factors against the closed form of an
// undamped element, the step reached on a jointed, damped glass plate with nothing else
// changed, the run stable at the scaled step where the unscaled model is not, the default
// left bit for bit, and the refusals naming their keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <spdlog/fmt/fmt.h>

#include "engine/setup/mass_scaling.h"
#include "engine/setup/scene.h"
#include "engine/core/timestep.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

const std::string kRefine = "[[bodies.refine]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.02]\nsize = 0.0008\n";
const std::string kJoints = "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n";

// A 40 x 20 mm glass plate, 3 mm mesh refined to 0.8 mm over its left quarter: a graded
// mesh whose triangles' limits spread over a factor of several.
std::string graded_plate(double damping, bool joints, const std::string& time_extra = "") {
  std::string s = plate_scene(0.04, 0.02, 0.003, 1.0, kRefine, damping);
  if (joints) s.insert(s.find("\n[[bodies]]"), kJoints);
  s.insert(s.find("end = 1") + 8, time_extra);
  return s;
}

std::string scaling(double step, double max_added = 0.01) {
  return fmt::format("mass_scaling = {{ stable_step = {:.17g}, max_added_mass = {:.17g} }}\n", step, max_added);
}

std::vector<double> limits(const Model& m) {
  const std::vector<double> rows = stiffness_row_sums(m);
  std::vector<double> dt(m.triangles.size());
  for (uint32_t t = 0; t < dt.size(); ++t) dt[t] = triangle_limit(m, rows, t).dt;
  return dt;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double node_mass_sum(const Model& m) { return std::accumulate(m.nodes.mass.begin(), m.nodes.mass.end(), 0.0); }

}  // namespace

// Without damping, joints or contact a triangle's limit is 2 / omega with omega^2 the
// largest eigenvalue of M_e^-1 K_e, and M_e is linear in the density: the limit grows as the
// square root of the scale, so the least scale for a step s is (s / dt)^2 exactly. The
// bisection stops at 1e-12 relative; 1e-10 leaves room for the eigen solver's round-off.
TEST(MassScaling, UndampedElementScaleIsTheSquareOfTheStepRatio) {
  const World plain = world_from(graded_plate(0.0, false));
  const std::vector<double> dt0 = limits(plain.model);
  const double step = quantile(dt0, 0.2);
  const World w = world_from(graded_plate(0.0, false, scaling(step, 1.0)));
  const auto& T = w.model.triangles;
  ASSERT_EQ(T.mass_scale.size(), T.size());
  uint32_t scaled = 0;
  double added = 0;
  for (uint32_t t = 0; t < T.size(); ++t) {
    const double expect = dt0[t] < step ? std::pow(step / dt0[t], 2) : 1.0;
    EXPECT_NEAR(T.mass_scale[t], expect, 1e-10 * expect) << "triangle " << t;
    if (dt0[t] < step) {
      ++scaled;
      added += (T.mass_scale[t] - 1.0) * 2500.0 * T.area0[t];
    }
  }
  EXPECT_EQ(w.report.mass_scaling.triangles, scaled);
  EXPECT_GT(scaled, T.size() / 10);
  EXPECT_NEAR(w.report.mass_scaling.added_mass, added, 1e-12 * added);
  // Mass is where the report says: the node masses sum to the scaled total (round-off of
  // a few thousand additions, 1e-12).
  const double total = node_mass_sum(plain.model);
  EXPECT_NEAR(node_mass_sum(w.model), total + added, 1e-12 * total);
  EXPECT_NEAR(w.report.mass_scaling.total_mass, total, 1e-12 * total);
  EXPECT_GE(w.model.dt_stable, step * (1 - 1e-12));
}

// The beam's case: jointed glass (every triangle owns its nodes) with damping beta = 1. The
// step asked for is reached in one round; only the triangles below it change; their
// stiffness, damping and joints do not (the limit without the joint and damping terms moves
// exactly as the density does).
TEST(MassScaling, JointedDampedGlassReachesTheStepInOneRound) {
  const World plain = world_from(graded_plate(1.0, true));
  const std::vector<double> dt0 = limits(plain.model);
  const double step = quantile(dt0, 0.1);
  const World w = world_from(graded_plate(1.0, true, scaling(step)));
  const auto& T = w.model.triangles;
  EXPECT_EQ(w.report.mass_scaling.rounds, 1);
  EXPECT_GE(w.model.dt_stable, step * (1 - 1e-12));
  EXPECT_LT(plain.model.dt_stable, 0.9 * step);  // the case is not trivial
  const std::vector<double> dt1 = limits(w.model);
  for (uint32_t t = 0; t < T.size(); ++t) {
    if (dt0[t] >= step) {
      EXPECT_EQ(T.mass_scale[t], 1.0) << "triangle " << t;
      EXPECT_EQ(dt1[t], dt0[t]) << "triangle " << t;
    } else {
      EXPECT_GT(T.mass_scale[t], 1.0);
      // The least scale: the limit lands on the step (the bisection's 1e-12, rounded up).
      EXPECT_NEAR(dt1[t], step, 1e-9 * step) << "triangle " << t;
    }
  }
  EXPECT_EQ(w.model.crack.penalty, plain.model.crack.penalty);
  EXPECT_EQ(w.model.materials.viscous_per_h, plain.model.materials.viscous_per_h);
  EXPECT_EQ(w.model.joints.size(), plain.model.joints.size());
}

// Without the key, or with a step every triangle already reaches, the model is the unscaled
// one bit for bit (node masses, step).
TEST(MassScaling, StepAlreadyMetLeavesTheModelUnchanged) {
  const World plain = world_from(graded_plate(1.0, true));
  const World w = world_from(graded_plate(1.0, true, scaling(0.5 * plain.model.dt_stable)));
  EXPECT_TRUE(w.model.triangles.mass_scale.empty());
  EXPECT_EQ(w.report.mass_scaling.triangles, 0u);
  EXPECT_EQ(w.model.nodes.mass, plain.model.nodes.mass);
  EXPECT_EQ(w.model.dt_stable, plain.model.dt_stable);
}

// Kicked, clamped at the left edge (energy_growth: tests/builders.h). The point of it: at the
// scaled step the scaled model runs stably, where the unscaled one,
// at the same step, does not. The step is twice the unscaled estimate, beyond its real limit
// (within 1.2-1.3x of the estimate on the beam, docs/performance-history.md).
TEST(MassScaling, ScaledModelIsStableAtAStepTheUnscaledOneIsNot) {
  const std::string kick = "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.02]\nfix = [\"x\", \"y\"]\n";
  auto scene = [&](const std::string& time_extra) {
    std::string s = graded_plate(1.0, true, time_extra) + kick;
    s.replace(s.find("mesh_size"), 0, "velocity = [0.02, -0.05]\n");
    return s;
  };
  World plain = world_from(scene(""));
  const double step = 2.0 * plain.model.dt_stable;
  World scaled = world_from(scene(scaling(step, 0.2)));
  ASSERT_GT(scaled.report.mass_scaling.triangles, 0u);
  scaled.model.dt = 0.95 * step;
  plain.model.dt = 0.95 * step;
  EXPECT_LE(energy_growth(scaled, 4000, 50), 1.0 + 1e-9);
  EXPECT_GT(energy_growth(plain, 4000, 50), 10.0);
}

TEST(MassScaling, TooMuchAddedMassNamesTheKey) {
  const World plain = world_from(graded_plate(1.0, true));
  try {
    world_from(graded_plate(1.0, true, scaling(20.0 * plain.model.dt_stable, 0.01)));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("time.mass_scaling.max_added_mass"), std::string::npos) << e.what();
  }
  try {
    world_from(graded_plate(1.0, true, "mass_scaling = { stable_step = -1.0 }\n"));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("time.mass_scaling.stable_step"), std::string::npos) << e.what();
  }
  try {
    world_from(graded_plate(1.0, true, "mass_scaling = { step = 1e-8 }\n"));
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("time.mass_scaling.step"), std::string::npos) << e.what();
  }
}
