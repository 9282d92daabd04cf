// Checkpoint and restart: 2N steps against N steps, checkpoint, resume, N steps, with
// fracture, contact and interface state active: every dataset and every state column
// identical. Signals: SIGTERM leaves a valid checkpoint and exit status 130; after SIGKILL
// the result file opens and its series are whole up to the last flush.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/io/checkpoint.h"
#include "engine/setup/builder.h"
#include "engine/setup/continuation.h"
#include "engine/setup/prestress.h"
#include "engine/setup/scene.h"
#include "engine/run/progress.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "engine/core/state_columns.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

// A notched glass plate pulled apart (fracture), with a PVB layer bonded on top (interface)
// and contact among all bodies (the glass fragments, and glass/PVB once debonded).
std::string scene() {
  return std::string("[time]\nend = 1.6e-5\n[output]\nseries_every = 1.0e-7\nframes_every = 4.0e-6\n") +
         "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
         "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
         "shape = { type = \"polygon\", points = [[0.0, 0.0], [0.03, 0.0], [0.03, 0.015], [0.0, 0.015], "
         "[0.0, 0.0085], [0.008, 0.0075], [0.0, 0.0065]] }\n"
         "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.001\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.015], max = [0.03, 0.0165] }\n"
         "[[interfaces]]\nbetween = [\"plate\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.03, 0.0]\nvelocity = [0.0, -1.5]\n"
         "[[supports]]\nbody = \"pvb\"\nmin = [0.0, 0.0165]\nmax = [0.03, 0.0165]\nvelocity = [0.0, 1.5]\n"
         "[contact]\npairs = \"all\"\nfriction = 0.2\n";
}

std::string tmp(const char* name) { return temp_path(name); }

int run_cli(const std::string& args) {
  const int status = std::system((std::string(SHATTER_BINARY) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Resumes `w` from the checkpoint `cp` and runs it to its end on 2 threads, appending to `out`;
// the step it resumed at.
uint64_t resume_to_end(World& w, const std::string& cp, const std::string& out) {
  const CheckpointInfo info = resume_checkpoint(cp, w);
  const uint64_t from = w.state.step;
  RunOptions o;
  o.threads = 2;
  o.output = out;
  o.resume = &info;
  run_simulation(w, o, nullptr);
  return from;
}

// The resumed run against the straight one: every state column and every dataset (non-const:
// differing_columns visits the states through their columns).
void expect_same_run(World& straight, World& resumed, const std::string& a, const std::string& b) {
  for (const auto& c : differing_columns(straight.state, resumed.state)) ADD_FAILURE() << "state column " << c << " differs";
  H5File fa = H5File::open_read(a), fb = H5File::open_read(b);
  const auto names = list_datasets(fa);
  ASSERT_EQ(names, list_datasets(fb));
  for (const auto& d : names) EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << "dataset " << d << " differs";
}

}  // namespace

TEST(Checkpoint, ResumeIsBitwiseIdenticalToAnUninterruptedRun) {
  const std::string a = tmp("shatter_cp_a.h5"), b = tmp("shatter_cp_b.h5"), cp = tmp("shatter_cp_b.checkpoint.h5");
  World full = world_from(scene());
  RunOptions oa;
  oa.threads = 2;
  oa.output = a;
  run_simulation(full, oa, nullptr);
  ASSERT_GT(full.state.events.time.size(), 3u) << "no fracture in the test scene";

  World first = world_from(scene());
  const uint64_t half = StepClock(first).last_step() / 2;
  RunOptions ob;
  ob.threads = 1;  // the halves on other thread counts than the full run, on purpose
  ob.output = b;
  ob.checkpoint = cp;
  ob.stop_after_step = half;
  const RunResult r1 = run_simulation(first, ob, nullptr);
  ASSERT_TRUE(r1.stopped);
  ASSERT_EQ(r1.checkpoint, cp);

  World second = world_from(scene());
  EXPECT_EQ(resume_to_end(second, cp, b), half);
  expect_same_run(full, second, a, b);
  EXPECT_GT(full.state.contact.searches, 1u);
  EXPECT_GT(full.model.xn_end, full.model.xn_begin);
}

namespace {

// The checkpoint of the scene's first 10 steps (result and checkpoint named from `stem`).
std::string ten_step_checkpoint(const std::string& stem) {
  const std::string cp = tmp((stem + ".checkpoint.h5").c_str());
  World w = world_from(scene());
  RunOptions o;
  o.output = tmp((stem + ".h5").c_str());
  o.checkpoint = cp;
  o.stop_after_step = 10;
  run_simulation(w, o, nullptr);
  return cp;
}

}  // namespace

TEST(Checkpoint, ResumeOfAnotherSceneIsRefused) {
  const std::string cp = ten_step_checkpoint("shatter_cp_c");
  std::string other = scene();
  other.replace(other.find("friction = 0.2"), 14, "friction = 0.3");
  World x = world_from(other);
  try {
    resume_checkpoint(cp, x);
    ADD_FAILURE() << "another friction was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.friction differs: 0.2 in the checkpoint, 0.3 in this run"),
              std::string::npos)
        << e.what();
  }
}

// The state is the mesh's as this build numbers it: a checkpoint whose nodes lie elsewhere or are
// numbered otherwise (equal counts) is refused; one written before the fingerprint was recorded
// (2026-12-24) is read as before, on the counts.
TEST(Checkpoint, ResumeOfAnotherNumberingIsRefused) {
  const std::string cp = ten_step_checkpoint("shatter_cp_n");
  auto refusal = [&](World& x) {
    try {
      resume_checkpoint(cp, x);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  World same = world_from(scene());
  EXPECT_EQ(refusal(same), "accepted");
  World moved = world_from(scene());
  auto& x0 = moved.model.nodes.x0;
  std::swap(x0.front(), x0.back());  // two nodes' numbers exchanged (in x; the first and last lie apart)
  ASSERT_NE(x0.front(), x0.back());
  EXPECT_NE(refusal(moved).find("nodes' places or numbering"), std::string::npos) << refusal(moved);
  {
    H5File f = H5File::open_rw(cp);
    ASSERT_GE(H5Adelete_by_name(f.id(), "/state", "mesh_fnv1a", H5P_DEFAULT), 0);
  }
  World old = world_from(scene());
  EXPECT_EQ(refusal(old), "accepted");
  World old_moved = world_from(scene());
  std::swap(old_moved.model.nodes.x0.front(), old_moved.model.nodes.x0.back());
  EXPECT_EQ(refusal(old_moved), "accepted");  // what the counts cannot see
}

// Continuing a finished run to a later end: the first run's end-of-run checkpoint, resumed
// with only time.end changed, gives the series, events and frames of the run made to the
// later end at once, bit for bit. The first end is no sample or frame of the cadence, so the
// sample and frame the first run took there (because it ended) must be left out.
TEST(Checkpoint, ContinuedToALaterEndEqualsTheUninterruptedRun) {
  const std::string whole = tmp("shatter_cont_whole.h5"), part = tmp("shatter_cont_part.h5");
  const std::string cp = default_checkpoint_path(part);
  std::filesystem::remove(cp);
  World full = world_from(scene());
  RunOptions oa;
  oa.threads = 2;
  oa.output = whole;
  run_simulation(full, oa, nullptr);

  std::string early = scene();
  early.replace(early.find("end = 1.6e-5"), 12, "end = 0.77e-5");
  World first = world_from(early);
  const StepClock c(first);
  ASSERT_FALSE(c.regular_sample(c.last_step()));
  ASSERT_FALSE(c.regular_frame(c.last_step()));
  RunOptions ob;
  ob.output = part;
  ob.checkpoint_every = 1e-5;  // after the end: only the end-of-run checkpoint
  const RunResult r1 = run_simulation(first, ob, nullptr);
  ASSERT_FALSE(r1.stopped);
  ASSERT_EQ(r1.checkpoint, cp);

  World second = world_from(scene());
  const CheckpointInfo info = resume_checkpoint(cp, second);
  EXPECT_EQ(info.checkpoint_every, 1e-5);
  RunOptions oc;
  oc.threads = 2;
  oc.output = part;
  oc.resume = &info;
  run_simulation(second, oc, nullptr);
  H5File fa = H5File::open_read(whole), fb = H5File::open_read(part);
  const auto names = list_datasets(fa);
  ASSERT_EQ(names, list_datasets(fb));
  std::size_t compared = 0;
  for (const auto& d : names)
    if (d.rfind("/meta", 0) != 0) {
      EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << "dataset " << d << " differs";
      ++compared;
    }
  EXPECT_GT(compared, 40u);
  EXPECT_GT(full.state.events.time.size(), 3u);
}

// The command a run prints when it is stopped by a signal works as printed: a run with --set
// overrides, stopped by SIGTERM, continued by the printed `shatter run --resume CP` (no scene,
// no overrides repeated) and a later --end-time, gives the run made to that end at once.
TEST(Checkpoint, ThePrintedResumeCommandContinuesTheRun) {
  const std::string scene_file = std::string(SHATTER_SOURCE_DIR) + "/scenes/examples/default.toml";
  const std::string dir = tmp("resume_cli");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string sets = " --set time.safety=0.45 --set output.series_every=2e-6";
  ASSERT_EQ(run_cli("run " + scene_file + " --quiet --end-time 4e-4 -o " + dir + "/whole.h5" + sets), 0);
  const std::string part = dir + "/part.h5";
  const int term = run_cli("run " + scene_file + " --quiet --end-time 2e-4 -o " + part + sets +
                           " & pid=$!; for i in $(seq 600); do [ -f " + part + " ] && break; sleep 0.05; done; "
                           "sleep 0.5; kill -TERM $pid; wait $pid; exit $?");
  ASSERT_EQ(term, 130);
  std::ifstream log(dir + "/part.log");
  std::string line, printed;
  while (std::getline(log, line))
    if (auto at = line.find("resume with: "); at != std::string::npos) printed = line.substr(at + 13);
  ASSERT_EQ(printed.rfind("shatter run --resume ", 0), 0u) << printed;
  // Run as printed (the binary by its path), then on to a later end.
  ASSERT_EQ(run_cli(printed.substr(8) + " --quiet"), 0) << printed;
  ASSERT_EQ(run_cli(printed.substr(8) + " --quiet --end-time 4e-4"), 0) << printed;
  H5File fa = H5File::open_read(dir + "/whole.h5"), fb = H5File::open_read(part);
  const auto names = list_datasets(fa);
  ASSERT_EQ(names, list_datasets(fb));
  for (const auto& d : names)
    if (d.rfind("/meta", 0) != 0) EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << "dataset " << d << " differs";
  // A physics key given anew that differs is refused by name (exit 2).
  EXPECT_EQ(run_cli(printed.substr(8) + " --quiet --end-time 5e-4 --set time.safety=0.4 2> " + dir + "/refused.txt"), 2);
  std::ifstream why(dir + "/refused.txt");
  const std::string text((std::istreambuf_iterator<char>(why)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("time.safety differs: 0.45 in the checkpoint, 0.4 in this run"), std::string::npos) << text;
}

// A child run killed with SIGTERM finishes its step, writes a checkpoint and exits 130;
// killed with SIGKILL, its result file still opens with whole series.
TEST(Checkpoint, SignalsLeaveUsableFiles) {
  const std::string scene_file = std::string(SHATTER_SOURCE_DIR) + "/scenes/examples/default.toml";
  const std::string out = tmp("shatter_sig.h5"), cp = tmp("shatter_sig.checkpoint.h5");
  std::filesystem::remove(cp);
  // Each child is signalled only once its result file exists: by then the handler is
  // installed and the run is stepping (on a loaded machine meshing can take seconds).
  auto after_start = [](const std::string& file, double delay) {
    return " & pid=$!; for i in $(seq 600); do [ -f " + file + " ] && break; sleep 0.05; done; sleep " +
           std::to_string(delay) + "; ";
  };
  std::filesystem::remove(out);
  const int term = run_cli("run " + scene_file + " --quiet --end-time 0.01 -o " + out + after_start(out, 1.0) +
                           "kill -TERM $pid; wait $pid; exit $?");
  EXPECT_EQ(term, 130);
  ASSERT_TRUE(std::filesystem::exists(cp));
  {
    const SceneSpec spec = load_scene_file(scene_file, {"time.end=0.01", "output.file=\"" + out + "\""});
    World w = build_world(spec);
    const CheckpointInfo info = resume_checkpoint(cp, w);
    EXPECT_GT(w.state.step, 0u);
    H5File f = H5File::open_read(out);
    EXPECT_EQ(f.read_doubles("/series/time").size(), info.series_samples);
  }
  for (int delay_ms : {300, 900, 1700}) {
    const std::string killed = tmp(("shatter_kill_" + std::to_string(delay_ms) + ".h5").c_str());
    std::filesystem::remove(killed);
    run_cli("run " + scene_file + " --quiet --end-time 0.01 -o " + killed + after_start(killed, delay_ms / 1000.0) +
            "kill -KILL $pid; wait $pid; exit 0");
    H5File f = H5File::open_read(killed);
    const auto t = f.read_doubles("/series/time");
    EXPECT_EQ(f.read_doubles("/series/energy/kinetic").size(), t.size()) << delay_ms;
    EXPECT_EQ(f.read_doubles("/series/sensors/RF1/velocity_y").size(), t.size()) << delay_ms;
    for (std::size_t i = 1; i < t.size(); ++i) ASSERT_GT(t[i], t[i - 1]) << "sample " << i;
  }
}

// A resumed run's progress counts its own steps: the rate is the steps since the resume over
// the wall time since the resume, and the ETA extrapolates this run's share of the remaining
// time, not the whole run's. Oracle: halfway from the resume point (t0 = 0.5) to the end
// (1.0), the ETA equals the elapsed time, and 1,000 steps in that time give 1,000 / elapsed
// steps/s (the printed figures are rounded: 3 significant digits, whole seconds).
TEST(Checkpoint, ResumedProgressCountsOnlyItsOwnSteps) {
  Progress p(1.0, false, 0.5, 400000);
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  ::testing::internal::CaptureStderr();
  p.update(0.75, 401000);
  const std::string line = ::testing::internal::GetCapturedStderr();
  double rate = 0, elapsed = 0, eta = 0;
  const auto at = line.find("step 401000");
  ASSERT_NE(at, std::string::npos) << line;
  ASSERT_EQ(std::sscanf(line.c_str() + at, "step 401000 %lf steps/s elapsed %lf s ETA %lf s", &rate, &elapsed, &eta), 3)
      << line;
  EXPECT_NEAR(elapsed, 2.0, 0.6) << line;
  EXPECT_NEAR(eta, elapsed, 0.6) << line;  // both rounded to whole seconds
  EXPECT_NEAR(rate, 1000.0 / 1.6, 1000.0 / 1.6 * 0.3) << line;  // sleep jitter of a loaded machine
}

// A run of a tempered ply resumed without its relaxation (StartState::checkpoint, what
// `shatter run --resume` builds): the checkpoint holds the relaxed state, so the resumed run
// ends with every state column and dataset of the uninterrupted run. The oracle is that run;
// the world before the checkpoint is read is shown to be unrelaxed (it differs from the relaxed
// state at t = 0), so the checkpoint is what supplies the relaxed state.
TEST(Checkpoint, AResumedTemperedPlyTakesItsRelaxedStateFromTheCheckpoint) {
  // A 30 mm strip of 8 mm glass with 20 MPa of mid-plane tension, notched 0.4 mm into its lower
  // face, held at the left end and drawn at 3 m/s at the right.
  const std::string text =
      "[time]\nend = 4e-5\n[output]\nseries_every = 1.0e-7\nframes_every = 1.0e-5\n" + glass_material("glass", 0.1) +
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[[bodies]]\nname = \"ply\"\nmaterial = \"glass\"\nmesh_size = 0.0008\n"
      "shape = { type = \"polygon\", points = [[0.0, 0.0], [0.0147, 0.0], [0.015, 0.0004], [0.0153, 0.0], "
      "[0.03, 0.0], [0.03, 0.008], [0.0, 0.008]] }\n"
      "residual_stress = { mid_plane_tension = 20e6 }\n"
      "[[supports]]\nbody = \"ply\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.008]\nfix = [\"x\"]\n"
      "[[supports]]\nbody = \"ply\"\nmin = [0.03, 0.0]\nmax = [0.03, 0.008]\nvelocity = [3.0, 0.0]\n"
      "directions = [\"x\"]\n";
  const SceneSpec spec = load_scene_text(text, "test.toml");
  const std::string a = tmp("shatter_cp_rs_a.h5"), b = tmp("shatter_cp_rs_b.h5"), cp = tmp("shatter_cp_rs_b.checkpoint.h5");
  World full = build_world(spec);
  ASSERT_GT(full.report.relax.steps, 0u) << "the scene was not relaxed";
  EXPECT_FALSE(full.report.relax.from_checkpoint);
  const State relaxed = full.state;
  RunOptions oa;
  oa.threads = 2;
  oa.output = a;
  run_simulation(full, oa, nullptr);

  World first = build_world(spec);
  const uint64_t half = StepClock(first).last_step() / 2;
  RunOptions ob;
  ob.threads = 1;
  ob.output = b;
  ob.checkpoint = cp;
  ob.stop_after_step = half;
  ASSERT_TRUE(run_simulation(first, ob, nullptr).stopped);

  World second = build_world(spec, SetupOptions{StartState::checkpoint, {}});
  EXPECT_EQ(second.report.relax.steps, 0u);
  EXPECT_TRUE(second.report.relax.from_checkpoint);
  EXPECT_NE(relax_summary(second.report.relax).find("the checkpoint's"), std::string::npos);
  EXPECT_NE(second.state.nodes.x, relaxed.nodes.x) << "the unrelaxed world already had the relaxed positions";
  EXPECT_NE(second.state.energy0, relaxed.energy0);
  EXPECT_EQ(resume_to_end(second, cp, b), half);
  std::printf("relaxed in %llu steps; %llu steps in all, resumed at %llu; %llu broken joints\n",
              static_cast<unsigned long long>(full.report.relax.steps), static_cast<unsigned long long>(full.state.step),
              static_cast<unsigned long long>(half), static_cast<unsigned long long>(full.state.events.broken));
  EXPECT_GT(full.state.events.broken, 0u) << "nothing broke: the test would not see the fracture state resumed";
  expect_same_run(full, second, a, b);
}
