// System probe_peak against the force at every step. The scene: a glass disc hitting a glass
// block at 5 m/s (sensors_test's), its contact probe "pair" between the two. The oracle is the
// probe's own force |F| at every step of a run sampled every step: a max is exact, so the peak
// at a sample is bit for bit the largest |F| over the steps since the previous cadence sample,
// this one included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "engine/io/checkpoint.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/clock.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "engine/setup/continuation.h"
#include "tests/builders.h"

using namespace shatter;

namespace {

std::string scene(double end) {
  return shatter::testing::contact_header(end) + shatter::testing::disc_body("disc", 0.0, 0.0101, 0.01, 0.0, -5.0, 0.001) +
         "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
         "shape = { type = \"rectangle\", min = [-0.02, -0.01], max = [0.02, 0.0] }\n"
         "[contact]\npairs = [ { between = [\"disc\", \"block\"] } ]\n"
         "[[probes]]\nname = \"pair\"\nbetween = [\"disc\", \"block\"]\n";
}

constexpr uint64_t kSteps = 3000;

// |F| of the probe at every step (a run sampled every step).
std::vector<double> every_step_force() {
  World w = shatter::testing::world_from(scene(3e-5));
  std::vector<double> f;
  shatter::testing::advance(w, kSteps, 1, 1, [&](const World& v, double) {
    f.push_back(std::hypot(v.state.contact.probe_fx[0], v.state.contact.probe_fy[0]));
  });
  return f;
}

}  // namespace

// Sampled every step, the peak is that step's |F|; sampled every 7th step, it is the largest
// |F| of the 7 steps up to the sample, while the samples themselves miss the run's largest force.
TEST(ProbePeak, IsTheLargestForceOverTheStepsSinceTheLastSample) {
  const std::vector<double> f = every_step_force();
  ASSERT_GT(std::count_if(f.begin(), f.end(), [](double v) { return v > 0; }), 100) << "the disc never hit the block";
  World fine = shatter::testing::world_from(scene(3e-5));
  shatter::testing::advance(fine, kSteps, 1, 1, [&](const World& v, double) {
    EXPECT_EQ(v.state.contact.probe_peak[0], f[v.state.step - 1]);
  });
  World coarse = shatter::testing::world_from(scene(3e-5));
  double largest_sample = 0, largest_peak = 0;
  shatter::testing::advance(coarse, kSteps, 2, 7, [&](const World& v, double) {
    const uint64_t n = v.state.step - 1;
    const uint64_t from = n >= 6 ? n - 6 : 0;
    EXPECT_EQ(v.state.contact.probe_peak[0], *std::max_element(f.begin() + from, f.begin() + n + 1)) << "step " << n;
    largest_sample = std::max(largest_sample, std::hypot(v.state.contact.probe_fx[0], v.state.contact.probe_fy[0]));
    largest_peak = std::max(largest_peak, v.state.contact.probe_peak[0]);
  });
  const double largest = *std::max_element(f.begin(), f.begin() + 7 * ((kSteps - 1) / 7) + 1);
  EXPECT_EQ(largest_peak, largest);
  EXPECT_LT(largest_sample, largest);
}

// A sample taken only because a run ends there (end_only) does not start the interval again:
// the next cadence sample still covers every step since the last cadence sample, so a run
// continued past that end gives the uninterrupted run's peaks.
TEST(ProbePeak, AnEndOnlySampleDoesNotStartTheIntervalAgain) {
  const std::vector<double> f = every_step_force();
  World w = shatter::testing::world_from(scene(3e-5));
  const Schedule schedule(w.model, 1);
  // Cadence every 20 steps; an end-only sample at the largest force, after the cadence sample
  // before it: a restart there would leave that force out of the next cadence sample's peak.
  const uint64_t end_at = std::max_element(f.begin(), f.end()) - f.begin();
  ASSERT_NE(end_at % 20, 0u);
  const uint64_t cadence_at = 20 * (end_at / 20);
  ASSERT_GT(f[end_at], *std::max_element(f.begin() + end_at + 1, f.begin() + cadence_at + 21));
  for (uint64_t n = 0; n <= cadence_at + 20; ++n) {
    StepInfo info = StepInfo::fixed(w.model.dt, n, n % 20 == 0 || n == end_at);
    info.end_only = n == end_at;
    schedule.step(w.model, w.state, info);
    w.state.step = n + 1;
    if (n == end_at)
      EXPECT_EQ(w.state.contact.probe_peak[0], *std::max_element(f.begin() + cadence_at + 1, f.begin() + end_at + 1));
  }
  EXPECT_EQ(w.state.contact.probe_peak[0], *std::max_element(f.begin() + cadence_at + 1, f.begin() + cadence_at + 21));
}

// The series' probes/pair/peak of a run stopped off the cadence, during the impact, and
// continued from its end-of-run checkpoint to a later end is the uninterrupted run's, bit for
// bit, and the checkpoint carries the interval's running peak (the end-only sample's logic
// itself is the test above's: here the largest force of the cut interval may fall after the cut).
TEST(ProbePeak, AContinuedRunKeepsTheUninterruptedRunsPeaks) {
  const std::string whole = shatter::testing::temp_path("probe_peak_whole.h5"), part = shatter::testing::temp_path("probe_peak_part.h5");
  const std::string cp = default_checkpoint_path(part);
  std::filesystem::remove(cp);
  World full = shatter::testing::world_from(scene(3e-5));
  RunOptions oa;
  oa.output = whole;
  run_simulation(full, oa, nullptr);
  World first = shatter::testing::world_from(scene(2.23e-5));
  const StepClock c(first);
  ASSERT_FALSE(c.regular_sample(c.last_step()));
  RunOptions ob;
  ob.output = part;
  ob.checkpoint_every = 1e-3;  // after the end: only the end-of-run checkpoint
  run_simulation(first, ob, nullptr);
  World second = shatter::testing::world_from(scene(3e-5));
  const CheckpointInfo info = resume_checkpoint(cp, second);
  EXPECT_GT(second.state.contact.probe_peak_run[0], 0.0) << "the cut is not during the impact";
  EXPECT_EQ(second.state.contact.probe_peak_run, first.state.contact.probe_peak_run);
  RunOptions oc;
  oc.output = part;
  oc.resume = &info;
  run_simulation(second, oc, nullptr);
  H5File fa = H5File::open_read(whole), fb = H5File::open_read(part);
  const auto a = read_raw(fa, "/series/probes/pair/peak");
  EXPECT_TRUE(a == read_raw(fb, "/series/probes/pair/peak"));
  EXPECT_GT(a.size(), 100 * sizeof(double));
  std::vector<double> peaks(a.size() / sizeof(double));
  std::memcpy(peaks.data(), a.data(), a.size());
  EXPECT_GT(*std::max_element(peaks.begin(), peaks.end()), 0.0);
}

// A result and checkpoint written before the column existed (here: the column and the peaks'
// state removed from a new one) continue: the series gets the column with NaN for the samples
// written before, and the peaks from the resume on.
TEST(ProbePeak, AResultFromBeforeTheColumnContinuesWithNaNBeforeTheResume) {
  const std::string part = shatter::testing::temp_path("probe_peak_old.h5");
  const std::string cp = default_checkpoint_path(part);
  std::filesystem::remove(cp);
  World first = shatter::testing::world_from(scene(2.23e-5));
  RunOptions ob;
  ob.output = part;
  ob.checkpoint_every = 1e-3;
  run_simulation(first, ob, nullptr);
  {
    H5File r = H5File::open_rw(part), c = H5File::open_rw(cp);
    r.remove("/series/probes/pair/peak");
    c.remove("/state/contact/probe_peak_run");
    c.remove("/state/contact/probe_peak");
  }
  World second = shatter::testing::world_from(scene(3e-5));
  const CheckpointInfo info = resume_checkpoint(cp, second);
  EXPECT_EQ(second.state.contact.probe_peak_run, std::vector<double>(1, 0.0));
  RunOptions oc;
  oc.output = part;
  oc.resume = &info;
  run_simulation(second, oc, nullptr);
  H5File f = H5File::open_read(part);
  const auto raw = read_raw(f, "/series/probes/pair/peak");
  std::vector<double> peak(raw.size() / sizeof(double));
  std::memcpy(peak.data(), raw.data(), raw.size());
  ASSERT_GT(info.series_samples, 0u);
  ASSERT_GT(peak.size(), info.series_samples);
  for (std::size_t i = 0; i < peak.size(); ++i)
    EXPECT_EQ(std::isnan(peak[i]), i < info.series_samples) << "sample " << i;
}

// Probes are summed in groups of 16 over one pass of the pairs. With 18 probes, some the force
// on the disc from the block (probe 0's) and the others the force on the block from the disc,
// the two of the second group the other way round from the first group's first two (so a group
// that took the first group's probes would fail), every probe's force at every step is probe
// 0's bit for bit (the same sum), or its negation (Newton's third law: a pair's slot forces on
// its two sides cancel, to the rounding of each side's sum: the tolerance, 1e-9 of |F|, is far
// above that rounding of a few hundred terms and far below the 2 |F| of a probe taking the
// wrong side).
TEST(ProbePeak, EveryProbeOfEveryGroupTakesItsOwnSide) {
  auto reversed = [](int k) { return (k % 2 == 1) != (k >= 16); };
  std::string s = scene(1.5e-5);
  for (int k = 1; k < 18; ++k)
    s += "[[probes]]\nname = \"p" + std::to_string(k) + "\"\nbetween = " +
         (reversed(k) ? "[\"block\", \"disc\"]" : "[\"disc\", \"block\"]") + "\n";
  World w = shatter::testing::world_from(s);
  ASSERT_EQ(w.model.contact.probe_name.size(), 18u);
  int touching = 0;
  shatter::testing::advance(w, 1500, 1, 1, [&](const World& v, double) {
    const auto& C = v.state.contact;
    touching += C.probe_fy[0] != 0;
    const double tol = 1e-9 * std::hypot(C.probe_fx[0], C.probe_fy[0]);
    for (int k = 1; k < 18; ++k) {
      if (reversed(k)) {
        EXPECT_NEAR(-C.probe_fx[k], C.probe_fx[0], tol) << "probe " << k << " step " << v.state.step;
        EXPECT_NEAR(-C.probe_fy[k], C.probe_fy[0], tol) << "probe " << k << " step " << v.state.step;
        EXPECT_EQ(C.probe_peak[k], C.probe_peak[1]) << "probe " << k;
      } else {
        EXPECT_EQ(C.probe_fx[k], C.probe_fx[0]) << "probe " << k << " step " << v.state.step;
        EXPECT_EQ(C.probe_fy[k], C.probe_fy[0]) << "probe " << k << " step " << v.state.step;
        EXPECT_EQ(C.probe_peak[k], C.probe_peak[0]) << "probe " << k;
      }
    }
  });
  EXPECT_GT(touching, 100) << "the disc never hit the block";
}
