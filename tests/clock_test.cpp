// The run's clock (engine/run/clock.h) and the step that follows the shape: times, strides and
// the velocity step across a change of dt; the auto step's rule; determinism and resume of a
// run whose step changed. (The variable-step scheme itself: tests/central_difference_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include <spdlog/fmt/fmt.h>
#include <tbb/task_arena.h>

#include "engine/io/checkpoint.h"
#include "engine/setup/continuation.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/clock.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "engine/core/state_columns.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::plate_scene;
using testing::world_from;

std::string sampled_plate(double series_every, double frames_every) {
  std::string s = plate_scene(0.04, 0.02, 0.004, 1e-4);
  return s + fmt::format("[output]\nseries_every = {:.17g}\nframes_every = {:.17g}\n", series_every, frames_every);
}

TEST(Clock, FixedStepIsNTimesDtWithItsStrides) {
  // Before any change the clock is the fixed-step clock it replaced: t = n dt bit for bit,
  // samples every round(every / dt) steps, the last step the first with t >= end.
  const World w = world_from(sampled_plate(1e-6, 1e-5));
  const StepClock c(w);
  const double dt = w.model.dt;
  const uint64_t stride = static_cast<uint64_t>(std::llround(1e-6 / dt));
  EXPECT_EQ(c.last_step(), static_cast<uint64_t>(std::ceil(1e-4 / dt - 1e-9)));
  for (uint64_t n = 0; n <= c.last_step(); ++n) {
    ASSERT_EQ(c.time(n), static_cast<double>(n) * dt) << n;
    ASSERT_EQ(c.regular_sample(n), n % stride == 0 || c.regular_frame(n)) << n;
    ASSERT_EQ(c.info(n).velocity_dt(), dt);
  }
}

TEST(Clock, AChangeKeepsTheTimeTheGridAndTheEnd) {
  const World w = world_from(sampled_plate(1e-6, 1e-5));
  StepClock c(w);
  const double dt = w.model.dt, every = 1e-6;
  const uint64_t at = c.last_step() / 3;
  ASSERT_GT(at, 100u);
  const double t_at = c.time(at);
  ASSERT_TRUE(c.change(at, 0.37 * dt));
  EXPECT_FALSE(c.change(at, 0.37 * dt));  // the step in use: no change
  EXPECT_EQ(c.time(at), t_at);
  EXPECT_DOUBLE_EQ(c.time(at + 10), t_at + 10 * 0.37 * dt);
  // The velocity step of the first step after the change spans half of each.
  EXPECT_DOUBLE_EQ(c.info(at).velocity_dt(), 0.5 * (dt + 0.37 * dt));
  EXPECT_EQ(c.info(at + 1).velocity_dt(), 0.37 * dt);
  // The end: the last step reaches 1e-4 s, the one before does not.
  EXPECT_GE(c.time(c.last_step()), 1e-4 * (1 - 1e-12));
  EXPECT_LT(c.time(c.last_step() - 1), 1e-4);
  // After the change one sample per multiple of `every`, on the first step at or past it.
  uint64_t samples = 0;
  for (uint64_t n = at + 1; n <= c.last_step(); ++n)
    if (c.regular_sample(n)) {
      ++samples;
      const double k = std::floor(c.time(n) / every + 1e-6);
      ASSERT_LT(c.time(n) - k * every, 0.37 * dt * (1 + 1e-6)) << n;  // within one step past the grid point
    }
  const double expected = std::floor(1e-4 / every) - std::floor(t_at / every);
  EXPECT_NEAR(static_cast<double>(samples), expected, 1.0);
}

TEST(Clock, AutoStepRule) {
  // Lowered to safety L where dt exceeds it by more than 1e-3; raised where min(dt_first,
  // safety L) exceeds dt by more than 10 %; never above dt_first.
  const double s = 0.5, first = 1e-7;
  EXPECT_EQ(adapted_dt(first, first, s, 2 * first), first);             // the estimate itself: unchanged
  EXPECT_EQ(adapted_dt(first, first, s, 2 * first * (1 - 5e-4)), first);  // rounding band
  EXPECT_DOUBLE_EQ(adapted_dt(first, first, s, 1.6 * first), 0.8 * first);
  EXPECT_EQ(adapted_dt(0.8 * first, first, s, 1.7 * first), 0.8 * first);  // within 10 %: kept
  EXPECT_DOUBLE_EQ(adapted_dt(0.8 * first, first, s, 1.8 * first), 0.9 * first);
  EXPECT_EQ(adapted_dt(0.5 * first, first, s, INFINITY), first);  // every triangle clear: back to the first
}

// The plate squeezed fast enough that its elements' current limits fall below dt / safety:
// the auto step changes, the same on 1 and 2 threads, and a run checkpointed after the
// change and resumed equals the uninterrupted one in every state column.
std::string squeezed_plate() {
  std::string s = plate_scene(0.02, 0.01, 0.0025, 4e-5,
                              "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\"]\n"
                              "[[supports]]\nbody = \"plate\"\nmin = [0.02, 0.0]\nmax = [0.02, 0.01]\n"
                              "velocity = [-150.0, 0.0]\n",
                              0.05);
  s.replace(s.find("end = "), 0, "safety = 0.8\n");
  return s + "[output]\nseries_every = 2e-7\n";
}

TEST(Clock, TheAutoStepChangesDeterministicallyAndResumes) {
  World one = world_from(squeezed_plate()), two = world_from(squeezed_plate());
  RunOptions o1, o2;
  const std::string whole = testing::temp_path("clock_whole.h5");
  o1.output = whole;
  o1.threads = 1;
  o2.threads = 2;
  const RunResult r1 = run_simulation(one, o1, nullptr);
  run_simulation(two, o2, nullptr);
  ASSERT_GT(r1.dt_changes, 0u) << "the squeeze did not change the step";
  EXPECT_LT(one.state.clock.dt, one.model.dt);
  EXPECT_TRUE(testing::differing_columns(one.state, two.state).empty()) << testing::differing_columns(one.state, two.state)[0];

  // Stopped after the first change, checkpointed, resumed.
  const std::string out = testing::temp_path("clock_resume.h5"), cp = testing::temp_path("clock_resume.cp.h5");
  World first = world_from(squeezed_plate());
  RunOptions ob;
  ob.output = out;
  ob.checkpoint = cp;
  ob.stop_after_step = r1.steps * 3 / 4;
  const RunResult half = run_simulation(first, ob, nullptr);
  ASSERT_TRUE(half.stopped);
  ASSERT_GT(first.state.clock.changes, 0u) << "stopped before the step changed";
  World second = world_from(squeezed_plate());
  const CheckpointInfo info = resume_checkpoint(cp, second);
  RunOptions oc;
  oc.threads = 2;
  oc.output = out;
  oc.resume = &info;
  run_simulation(second, oc, nullptr);
  const auto d = testing::differing_columns(one.state, second.state);
  EXPECT_TRUE(d.empty()) << d[0];
  // The continued result file holds the uninterrupted one's series and frames.
  H5File fa = H5File::open_read(whole), fb = H5File::open_read(out);
  const auto da = list_datasets(fa);
  ASSERT_EQ(da, list_datasets(fb));
  for (const auto& name : da)
    if (name.rfind("/meta", 0) != 0) EXPECT_TRUE(read_raw(fa, name) == read_raw(fb, name)) << name;
}

}  // namespace
}  // namespace shatter
