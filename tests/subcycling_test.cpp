// Subcycling by power-of-two levels (time.subcycling, engine/core/subcycling.h).
#include <gtest/gtest.h>

#include <spdlog/fmt/fmt.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <map>
#include <tuple>

#include "engine/core/subcycling.h"
#include "engine/core/timestep.h"
#include "engine/run/clock.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

std::string with_subcycling(std::string scene, int levels) {
  scene.insert(scene.find("[time]\n") + 7, fmt::format("subcycling = {}\n", levels));
  return scene;
}

// A glass plate "coarse" (mesh `coarse_mesh`) beside a small finely meshed block "fine" at rest
// that sets the step; jointed (joints that never break), damped (beta `damping`), with the
// viscous term's form `viscous`. No contact: the block never acts on the plate.
std::string two_plates(double coarse_mesh, const std::string& time_extra, const std::string& viscous) {
  return fmt::format("[time]\nend = 1.0\nviscous = \"{}\"\n{}\n", viscous, time_extra) +
         glass_material("glass", 1.0) +
         "[materials.glass.fracture]\ntensile_strength = 1e10\nfracture_energy = 10.0\nenergy = \"y_geo\"\n" +
         fmt::format("[[bodies]]\nname = \"coarse\"\nmaterial = \"glass\"\nmesh_size = {:.17g}\n"
                     "shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [0.1, 0.05] }}\n",
                     coarse_mesh) +
         (time_extra.find("dt =") == std::string::npos
              ? "[[bodies]]\nname = \"fine\"\nmaterial = \"glass\"\nmesh_size = 0.0004\n"
                "shape = { type = \"rectangle\", min = [0.2, 0.0], max = [0.204, 0.004] }\n"
              : "");
}

// A smooth velocity field over the body "coarse" (m/s), a function of the reference position.
void swing(World& w) {
  const auto& N = w.model.nodes;
  for (std::size_t k = 0; k < N.size(); ++k) {
    if (w.model.bodies.name[N.body[k]] != "coarse") continue;
    w.state.nodes.vx[k] = std::sin(60.0 * N.x0[k] + 90.0 * N.y0[k]);
    w.state.nodes.vy[k] = std::cos(80.0 * N.x0[k] - 50.0 * N.y0[k]);
  }
}

// A node of a jointed body by its reference position and its triangle's reference centroid
// (every triangle has nodes of its own, so several share a position): the node of each key.
using Key = std::tuple<double, double, double, double>;
std::map<Key, std::size_t> nodes_by_key(const Model& m) {
  const auto& T = m.triangles;
  const auto& N = m.nodes;
  std::map<Key, std::size_t> at;
  for (uint32_t t = 0; t < T.size(); ++t) {
    const double cx = N.x0[T.n0[t]] + N.x0[T.n1[t]] + N.x0[T.n2[t]], cy = N.y0[T.n0[t]] + N.y0[T.n1[t]] + N.y0[T.n2[t]];
    for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]}) at[{N.x0[n], N.y0[n], cx, cy}] = n;
  }
  return at;
}

}  // namespace

// The levels keep the rules of engine/core/subcycling.h on a graded plate (3 mm, 0.8 mm over
// its left quarter): a triangle's and a joint's level at most its nodes', one level over every
// aligned block of triangles and of joints, a midpoint triangle's nodes at its level, and each
// triangle's step 2^level dt within its own limit at the run's margin dt / dt_stable.
TEST(Subcycling, TheLevelsKeepTheirRules) {
  for (const std::string viscous : {"lagged", "midpoint"}) {
    World w = world_from(with_subcycling(jointed_damped_plate("element", viscous), 3));
    const Model& m = w.model;
    ASSERT_EQ(m.nodes.level.size(), m.nodes.size());
    const auto& T = m.triangles;
    const auto& J = m.joints;
    const std::vector<double> rows = stiffness_row_sums(m);
    std::map<int, int> count;
    for (uint32_t t = 0; t < T.size(); ++t) {
      ++count[T.level[t]];
      for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]}) {
        EXPECT_LE(T.level[t], m.nodes.level[n]);
        if (m.materials.viscous_midpoint[T.material[t]]) EXPECT_EQ(T.level[t], m.nodes.level[n]);
      }
      if (t % kLevelBlock != 0 && T.body[t] == T.body[t - 1]) EXPECT_EQ(T.level[t], T.level[t - 1]) << "triangle " << t;
      EXPECT_LE(std::ldexp(m.dt, T.level[t]), m.dt / m.dt_stable * triangle_limit(m, rows, t).dt * (1 + 1e-12));
    }
    for (uint32_t j = 0; j < J.size(); ++j) {
      for (uint32_t n : {J.i0[j], J.i1[j], J.j0[j], J.j1[j]}) EXPECT_LE(J.level[j], m.nodes.level[n]);
      if (j % kLevelBlock != 0 && T.body[J.tri_a[j]] == T.body[J.tri_a[j - 1]])
        EXPECT_EQ(J.level[j], J.level[j - 1]) << "joint " << j;
    }
    // The fine quarter sets the step; of the rest, with the lagged term (whose limits are the
    // damped ones, so that the 3 mm part's exceed the fine part's more) 452 of 1,060 triangles
    // step 2 or 4 dt (`shatter check` of this plate: 1.33x fewer evaluations), with the midpoint
    // term 124.
    EXPECT_GT(count[0], 100) << viscous;
    EXPECT_GT(count[1] + count[2] + count[3], static_cast<int>(T.size()) / (viscous == "lagged" ? 3 : 10)) << viscous;
    EXPECT_FALSE(m.dt_auto) << "subcycling holds the step";
  }
}

// The oracle of the scheme: a body all of whose nodes are at level 3 steps exactly as the same
// body alone, without subcycling, at 8 dt (to round-off: 8 position updates of dt v against one
// of 8 dt v), in its motion and in the work its joints and its damping account for. Both forms
// of the viscous term.
TEST(Subcycling, ABodyAtLevelThreeStepsAsThatBodyAloneAtEightTimesTheStep) {
  for (const std::string viscous : {"lagged", "midpoint"}) {
    World sub = world_from(two_plates(0.008, "subcycling = 3\nsafety = 0.9", viscous));
    for (std::size_t k = 0; k < sub.model.nodes.size(); ++k)
      if (sub.model.bodies.name[sub.model.nodes.body[k]] == "coarse") ASSERT_EQ(sub.model.nodes.level[k], 3) << k;
    World alone = world_from(two_plates(0.008, fmt::format("dt = {:.17g}", 8 * sub.model.dt), viscous));
    ASSERT_EQ(alone.model.dt, 8 * sub.model.dt);
    swing(sub);
    swing(alone);
    const uint64_t coarse_steps = 400;
    // The states at t = 401 (8 dt) (positions) and the samples at 400 (8 dt).
    advance(sub, 8 * coarse_steps + 8, 1, 8 * 50);
    advance(alone, coarse_steps + 1, 1, 50);
    const std::map<Key, std::size_t> at = nodes_by_key(alone.model);
    double moved = 0, worst = 0;
    for (const auto& [key, k] : nodes_by_key(sub.model)) {
      if (sub.model.bodies.name[sub.model.nodes.body[k]] != "coarse") continue;
      const std::size_t q = at.at(key);
      moved = std::max(moved, std::hypot(alone.state.nodes.x[q] - alone.model.nodes.x0[q],
                                         alone.state.nodes.y[q] - alone.model.nodes.y0[q]));
      worst = std::max(worst, std::hypot(sub.state.nodes.x[k] - alone.state.nodes.x[q],
                                         sub.state.nodes.y[k] - alone.state.nodes.y[q]));
    }
    EXPECT_GT(moved, 1e-6) << viscous;
    // 3,208 steps of round-off in coordinates of 0.1 m (1e-17 m each) against a motion of 1e-6 m
    // or more: 1e-9 of the motion is far above it.
    EXPECT_LT(worst, 1e-9 * moved) << viscous;
    const auto& a = sub.state.energy;
    const auto& b = alone.state.energy;
    EXPECT_GT(b.dissipated_damping, 0.0);
    EXPECT_NEAR(a.dissipated_damping, b.dissipated_damping, 1e-9 * b.dissipated_damping) << viscous;
    EXPECT_NEAR(a.kinetic, b.kinetic, 1e-9 * b.kinetic) << viscous;
    EXPECT_NEAR(a.strain, b.strain, 1e-9 * b.strain) << viscous;
    EXPECT_NEAR(a.joint_stored, b.joint_stored, 1e-9 * b.joint_stored) << viscous;
    EXPECT_NEAR(energy_balance(sub.state), energy_balance(alone.state), 1e-9 * (b.kinetic + b.strain));
  }
}

// Stability at the edge: the graded jointed damped plate at safety 1 with every mode shaken in,
// under subcycling to 8 dt, with both forms of the viscous term, loses energy (the damping) and
// never gains; the same plate with every level one higher than its limit allows (the fine
// quarter at 2 dt) grows without bound, so the test tells a level too high.
TEST(Subcycling, AGradedPlateAtSafetyOneStaysStableAndOneLevelMoreDoesNot) {
  // Sampled every 128 steps: the samples on whole cycles, as a run's (engine/run/clock.h).
  auto growth = [](World& w, uint64_t steps) { return abs_energy_growth(w, steps, 128); };
  for (const std::string viscous : {"lagged", "midpoint"}) {
    World w = world_from(with_subcycling(jointed_damped_plate("element", viscous), 3));
    shake(w);
    EXPECT_LE(growth(w, 20000), 1.0 + 1e-9) << viscous;
    World high = world_from(with_subcycling(jointed_damped_plate("element", viscous), 3));
    for (auto* levels : {&high.model.nodes.level, &high.model.triangles.level, &high.model.joints.level})
      for (auto& k : *levels) k = static_cast<uint8_t>(std::min(k + 1, 3));
    shake(high);
    EXPECT_GT(growth(high, 20000), 1e3) << viscous;
  }
}

// With fracture, an interface, a Mooney-Rivlin layer, supports and contact (the determinism
// test's scene): every State column bitwise the same on 1 and 2 threads, and on a resume at half
// the steps (which is not a whole cycle); the PVB layer (6 mm here, so that most of its
// triangles are off its supported edge, whose nodes step dt) steps at least 2 dt.
TEST(Subcycling, SameBitsOnOneAndTwoThreadsAndOnResume) {
  const std::string scene = with_subcycling(fracture_interface_scene(0.021), 3);
  World a = ran(scene, 1), b = ran(scene, 2);
  ASSERT_GT(a.state.events.broken, 0u) << "no fracture: the test would compare little";
  int pvb_above = 0;
  for (uint32_t t = a.model.mr_begin; t < a.model.mr_end; ++t) pvb_above += a.model.triangles.level[t] > 0;
  EXPECT_GT(pvb_above, static_cast<int>(a.model.mr_end - a.model.mr_begin) / 2);
  for (const auto& c : differing_columns(a.state, b.state)) ADD_FAILURE() << "state column " << c << " differs";
  World resumed = resumed_at_half(scene, 2, 1, "subcycling_half");
  for (const auto& c : differing_columns(a.state, resumed.state)) ADD_FAILURE() << "resumed: column " << c << " differs";
}

// The clock puts the samples, frames, checkpoints and the last step on whole cycles: the
// strides the nearest whole number of cycles (at least one), the last step up to one.
TEST(Subcycling, TheClockKeepsWholeCycles) {
  World w = world_from(with_subcycling(plate_scene(0.02, 0.01, 0.002, 1.0), 3));
  const double dt = w.model.dt;
  w.model.end_time = 1001.3 * dt;
  OutputSettings out;
  out.series_every = 17.7 * dt;  // a stride of 18 steps: 2.25 cycles, so every 16 steps
  out.frames_every = 3.1 * dt;   // less than a cycle: every 8 steps
  StepClock clock(w.model, out, State{});
  clock.set_checkpoint_every(100.2 * dt);  // 12.5 cycles: every 96 or 104 steps
  EXPECT_EQ(clock.last_step(), 1008u);
  for (uint64_t n = 0; n <= clock.last_step(); ++n) {
    EXPECT_EQ(clock.regular_frame(n), n % 8 == 0) << n;
    EXPECT_EQ(clock.regular_sample(n), n % 8 == 0) << n;
    if (clock.checkpoint(n)) EXPECT_EQ((n + 1) % 8, 0u) << "checkpoint after step " << n;
  }
  out.frames_every = 0;
  StepClock series(w.model, out, State{});
  for (uint64_t n = 0; n < series.last_step(); ++n) EXPECT_EQ(series.regular_sample(n), n % 16 == 0) << n;
}

// The run's check of the current shapes tests each triangle against its own level's step: a
// triangle at level 2 or more, flattened step by step (a corner moved towards the opposite edge:
// its stiffness grows as one over its altitude, its mass stays), is first diagnosed
// while the same shape still passes at level 0 (its limit between dt and 2^level dt), and the
// diagnosis names its level and the triangle (at safety 0.9, so that nothing else is near its
// limit).
TEST(Subcycling, TheStepCheckTestsATriangleAgainstItsLevelsStep) {
  std::string scene = with_subcycling(jointed_damped_plate("element", "lagged"), 3);
  scene.replace(scene.find("safety = 1.0"), 12, "safety = 0.9");
  World w = world_from(scene);
  const auto& T = w.model.triangles;
  uint32_t t = 0;
  while (t < T.size() && T.level[t] < 2) ++t;
  ASSERT_LT(t, T.size());
  EXPECT_EQ(check_current_step(w.model, w.state), "");
  Model plain = w.model;
  plain.triangles.level.assign(T.size(), 0);
  const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
  auto& x = w.state.nodes.x;
  auto& y = w.state.nodes.y;
  const double mx = 0.5 * (x[n[1]] + x[n[2]]), my = 0.5 * (y[n[1]] + y[n[2]]);
  const double x0 = x[n[0]], y0 = y[n[0]];
  std::string why;
  for (double flatten = 1.0; flatten > 1e-3 && why.empty(); flatten *= 0.9) {
    x[n[0]] = mx + flatten * (x0 - mx);
    y[n[0]] = my + flatten * (y0 - my);
    why = check_current_step(w.model, w.state);
  }
  EXPECT_NE(why.find("subcycling level " + std::to_string(T.level[t])), std::string::npos) << why;
  EXPECT_NE(why.find("triangle " + std::to_string(t)), std::string::npos) << why;
  EXPECT_EQ(check_current_step(plain, w.state), "") << "the same shape at level 0";
  // dt = "auto" held at the estimate: at safety 1 the check allows the auto step's rounding slack,
  // so the plate runs (the limiting triangle's closed-form limit lies a rounding below dt).
  std::string edge = with_subcycling(jointed_damped_plate("element", "lagged"), 3);
  edge.replace(edge.find("end = 1\n"), 8, "end = 2e-7\n");
  EXPECT_NO_THROW(ran(edge, 1));
}

// A schedule made for two parts stepped on one thread takes every level's entities on that thread
// (Schedule::run_levels without owned runs): the same bits as a schedule made for one.
TEST(Subcycling, AScheduleForTwoPartsOnOneThreadGivesTheSameBits) {
  const std::string scene = with_subcycling(fracture_interface_scene(0.021), 3);
  World a = world_from(scene), b = world_from(scene);
  auto step = [](World& w, std::size_t parts) {
    const Schedule schedule(w.model, parts);
    tbb::task_arena arena(1);
    arena.execute([&] {
      for (uint64_t n = 0; n < 400; ++n) {
        schedule.step(w.model, w.state, StepInfo::fixed(w.model.dt, n, n % 64 == 0));
        w.state.step = n + 1;
      }
    });
  };
  step(a, 1);
  step(b, 2);
  for (const auto& c : differing_columns(a.state, b.state)) ADD_FAILURE() << "state column " << c << " differs";
  EXPECT_NE(a.state.nodes.x, world_from(scene).state.nodes.x) << "the steps moved nothing";
}
