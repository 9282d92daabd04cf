// time.stop: a run ends once a contact probe's force has stayed zero for zero_for after it first
// rose (the impactor has left), instead of stepping on to the end time. Oracles: the run stops at
// the first sample zero_for after the probe's last force (to one sample interval); what it wrote
// is, bit for bit, the beginning of the same run without the stop; a run stopped half-way and
// resumed ends with every state column of the straight run; a released run resumed takes no
// step; a misspelt probe is refused, naming the key.
#include <gtest/gtest.h>

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/setup/continuation.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "engine/setup/scene.h"
#include "tests/builders.h"

namespace shatter {
namespace {

constexpr double kEnd = 6e-5, kZeroFor = 1e-5, kSeries = 1e-7;  // contact_header samples every 0.1 us

// Two undamped glass discs collide head on and fly apart (Contact.DiscCollision...), with the
// force between them as the probe "hit".
std::string discs(bool stop) {
  return testing::contact_header(kEnd) + testing::disc_body("left", -0.01005, 0.0, 0.01, 5.0, 0.0, 0.001) +
         testing::disc_body("right", 0.01005, 0.0, 0.01, -3.0, 0.0, 0.001) + "[contact]\npairs = \"all\"\n" +
         "[[probes]]\nname = \"hit\"\nkind = \"contact_force\"\nbetween = [\"left\", \"right\"]\n" +
         (stop ? fmt::format("[time.stop]\nprobe = \"hit\"\nzero_for = {}\n", kZeroFor) : std::string());
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  return a.size() >= n && b.size() >= n && std::memcmp(a.data(), b.data(), n * sizeof(double)) == 0;
}

TEST(TimeStop, TheRunEndsWhenTheProbeHasHadNoForceForZeroFor) {
  const std::string a = testing::temp_path("time_stop_a.h5"), b = testing::temp_path("time_stop_b.h5");
  // Frames every 15 us: the released run's last regular one is at 30 us, before it ends.
  auto framed = [](std::string text) {
    return text.replace(text.find("series_every = 1e-7\n"), 20, "series_every = 1e-7\nframes_every = 1.5e-5\n");
  };
  World stopped = testing::world_from(framed(discs(true))), full = testing::world_from(framed(discs(false)));
  RunOptions o;
  o.threads = 2;
  o.output = a;
  const RunResult ra = run_simulation(stopped, o, nullptr);
  o.output = b;
  const RunResult rb = run_simulation(full, o, nullptr);
  ASSERT_TRUE(ra.released) << "the discs never released";
  EXPECT_FALSE(rb.released);
  const H5File fa = H5File::open_read(a), fb = H5File::open_read(b);
  const auto ta = fa.read_doubles("/series/time"), tb = fb.read_doubles("/series/time");
  const auto fx = fa.read_doubles("/series/probes/hit/force_x"), fy = fa.read_doubles("/series/probes/hit/force_y");
  double first = NAN, last = NAN;
  for (std::size_t i = 0; i < ta.size(); ++i)
    if (fx[i] != 0 || fy[i] != 0) {
      if (std::isnan(first)) first = ta[i];
      last = ta[i];
    }
  const double at = fa.read_attr_double("/meta", "released_at");
  std::printf("discs: contact from %.4g to %.4g us, released at %.4g us (%zu of %zu samples), %llu of %llu steps\n",
              first * 1e6, last * 1e6, at * 1e6, ta.size(), tb.size(), static_cast<unsigned long long>(ra.steps),
              static_cast<unsigned long long>(rb.steps));
  ASSERT_TRUE(std::isfinite(last)) << "no force on the probe";
  EXPECT_EQ(at, ta.back());
  EXPECT_GE(at - last, kZeroFor);
  EXPECT_LT(at - last, kZeroFor + kSeries * 1.001);
  EXPECT_LT(at, 0.9 * kEnd);
  EXPECT_FALSE(fb.has_attr("/meta", "released_at"));
  // Its last frame is the state it ended in (what a picture or a fragment count of the end reads).
  std::size_t frames = 0;
  while (fa.exists(fmt::format("/frames/{:06d}", frames))) ++frames;
  ASSERT_GT(frames, 1u);
  EXPECT_EQ(fa.read_attr_double(fmt::format("/frames/{:06d}", frames - 1), "time"), at);
  EXPECT_LT(fa.read_attr_double(fmt::format("/frames/{:06d}", frames - 2), "time"), at);
  // What the stopped run wrote is the start of the full run's series, bit for bit.
  for (const char* d : {"/series/time", "/series/probes/hit/force_x", "/series/energy/kinetic",
                        "/series/energy/balance_error"})
    EXPECT_TRUE(same_bits(fa.read_doubles(d), fb.read_doubles(d), ta.size())) << d;
  // And the full run's probe stays at zero from the stopped run's last force to where it stopped.
  const auto gx = fb.read_doubles("/series/probes/hit/force_x");
  for (std::size_t i = 0; i < tb.size() && tb[i] <= at; ++i)
    if (tb[i] > last) EXPECT_EQ(gx[i], 0.0) << "t = " << tb[i];
}

TEST(TimeStop, TheSameBitsOnResumeAndAReleasedRunTakesNoStep) {
  const std::string scene = discs(true);
  World straight = testing::ran(scene, 1);
  ASSERT_LT(straight.state.time, 0.9 * kEnd);
  ASSERT_GT(straight.state.time, 0.5 * kEnd) << "released before half-way: the resume below would not test it";
  World resumed = testing::resumed_at_half(scene, 2, 1, "time_stop_half");
  for (const auto& c : testing::differing_columns(straight.state, resumed.state))
    ADD_FAILURE() << "resumed: state column " << c << " differs";
  // The released run's own checkpoint, resumed: it is released already and takes no step.
  const std::string out = testing::temp_path("time_stop_end.h5"), cp = testing::temp_path("time_stop_end.checkpoint.h5");
  World w = testing::world_from(scene);
  RunOptions o;
  o.threads = 2;
  o.output = out;
  o.checkpoint = cp;
  o.checkpoint_every = 1e-5;
  const RunResult first = run_simulation(w, o, nullptr);
  ASSERT_TRUE(first.released);
  World again = testing::world_from(scene);
  const CheckpointInfo info = resume_checkpoint(cp, again);
  RunOptions r = o;
  r.resume = &info;
  const RunResult second = run_simulation(again, r, nullptr);
  EXPECT_TRUE(second.released);
  EXPECT_EQ(second.steps, first.steps);
  for (const auto& c : testing::differing_columns(w.state, again.state)) ADD_FAILURE() << "column " << c << " differs";
}

// A checkpoint written one step before the releasing sample (its time already zero_for past the
// probe's last force, so only the sample is missing): the resumed run takes that step, samples
// and ends where the straight run ends, with every state column the same.
TEST(TimeStop, ACheckpointJustBeforeTheReleaseResumesToTheSameEnd) {
  const std::string scene = discs(true);
  World straight = testing::world_from(scene);
  RunOptions o;
  o.threads = 2;
  const RunResult whole = run_simulation(straight, o, nullptr);
  ASSERT_TRUE(whole.released);
  const std::string out = testing::temp_path("time_stop_edge.h5"), cp = testing::temp_path("time_stop_edge.checkpoint.h5");
  World first = testing::world_from(scene);
  RunOptions h = o;
  h.output = out;
  h.checkpoint = cp;
  h.stop_after_step = whole.steps - 1;
  ASSERT_TRUE(run_simulation(first, h, nullptr).stopped);
  World second = testing::world_from(scene);
  const CheckpointInfo info = resume_checkpoint(cp, second);
  RunOptions r = o;
  r.output = out;
  r.resume = &info;
  const RunResult rest = run_simulation(second, r, nullptr);
  EXPECT_TRUE(rest.released);
  EXPECT_EQ(rest.steps, whole.steps);
  EXPECT_EQ(rest.released_at, whole.released_at);
  for (const auto& c : testing::differing_columns(straight.state, second.state)) ADD_FAILURE() << "column " << c << " differs";
}

TEST(TimeStop, AMisspeltProbeIsRefusedNamingTheKey) {
  std::string scene = discs(true);
  scene.replace(scene.find("probe = \"hit\""), 13, "probe = \"hti\"");
  try {
    load_scene_text(scene, "s.toml", {});
    FAIL() << "time.stop with an unknown probe was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("time.stop.probe"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean \"hit\""), std::string::npos) << m;
    // The error points at the line of the probe's key.
    const std::size_t line = 1 + std::count(scene.begin(), scene.begin() + scene.find("probe = \"hti\""), '\n');
    EXPECT_NE(m.find("s.toml:" + std::to_string(line) + ":"), std::string::npos) << m << " (line " << line << ")";
  }
}

}  // namespace
}  // namespace shatter
