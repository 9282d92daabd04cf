// Determinism: the same scene on 1 and 2 threads, and a rerun, gives bitwise identical
// datasets. On a mismatch the test names the dataset.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include <tbb/task_arena.h>

#include "engine/core/model_columns.h"
#include "engine/core/state_columns.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {
// A damped plate (about 6k triangles, so each parallel loop has several grains), driven
// on one side, clamped on the other, with sensors and frames.
std::string scene() {
  const std::string extra =
      "[output]\nseries_every = 2.0e-7\nframes_every = 5.0e-6\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.05]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.1, 0.0]\nmax = [0.1, 0.05]\nvelocity = [-2.0, 1.0]\nuntil = 3e-6\n"
      "[[sensors]]\nname = \"c\"\npoint = [0.05, 0.025]\nquantities = [\"stress\", \"max_principal_stress\", "
      "\"velocity\", \"acceleration\"]\n";
  return plate_scene(0.1, 0.05, 0.0013, 1.5e-5, extra, 0.5);
}

std::string run_to(const std::string& name, int threads) {
  const std::string path = temp_path(name);
  World w = world_from(scene());
  RunOptions o;
  o.threads = threads;
  o.output = path;
  run_simulation(w, o, nullptr);
  return path;
}

void expect_identical(const std::string& a, const std::string& b) {
  H5File fa = H5File::open_read(a), fb = H5File::open_read(b);
  const auto da = list_datasets(fa), db = list_datasets(fb);
  ASSERT_EQ(da, db);
  ASSERT_GT(da.size(), 20u);
  for (const auto& d : da) EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << "dataset " << d << " differs";
}
}  // namespace

TEST(Determinism, OneAndTwoThreadsAndRerunAreBitwiseIdentical) {
  World probe = world_from(scene());
  ASSERT_GT(probe.model.triangles.size(), 4000u);
  const std::string one = run_to("shatter_det_1.h5", 1);
  const std::string two = run_to("shatter_det_2.h5", 2);
  const std::string again = run_to("shatter_det_3.h5", 2);
  expect_identical(one, two);
  expect_identical(two, again);
  // The compared datasets carry motion: successive frames differ.
  H5File f = H5File::open_read(one);
  EXPECT_FALSE(f.read_doubles("/frames/000001/nodes/position") == f.read_doubles("/frames/000002/nodes/position"));
}

// Column by column (engine/core/state_columns.h, the list the checkpoint uses): a scene with
// fracture, an interface, a Mooney-Rivlin layer and contact gives every State column
// bitwise the same on 1 and 2 threads; a difference names the column.
TEST(Determinism, EveryStateColumnOnOneAndTwoThreads) {
  const std::string scene = fracture_interface_scene();
  World a = world_from(scene), b = world_from(scene);
  RunOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  run_simulation(a, o1, nullptr);
  run_simulation(b, o2, nullptr);
  ASSERT_GT(a.state.events.broken, 0u) << "no fracture: the test would compare little";
  for (const auto& c : differing_columns(a.state, b.state)) ADD_FAILURE() << "state column " << c << " differs";
  EXPECT_GT(state_bytes(a.state).size(), 90u);
}

// The setup is deterministic too: a scene that jitters its mesh and draws its joints' strengths
// (bodies.mesh_seed, materials.glass.fracture.strength) built in an arena of one thread and in
// one of two gives every Model column (engine/core/model_columns.h) and every initial State
// column bitwise the same; a difference names the column.
TEST(Determinism, EveryModelColumnOfTwoBuildsOnOneAndTwoThreads) {
  const std::string scene =
      std::string("[time]\nend = 1e-5\n") +
      "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[materials.glass.fracture.strength]\ndistribution = \"weibull\"\nmodulus = 7.0\nscale = 6.0e7\n"
      "flaws = \"surface\"\nreference = 0.01\nseed = 3\ninterior = \"flawless\"\n"
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\nmesh_seed = 5\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.03, 0.015] }\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.03, 0.0]\nvelocity = [0.0, -1.0]\n";
  World a, b;
  tbb::task_arena(1).execute([&] { a = world_from(scene); });
  tbb::task_arena(2).execute([&] { b = world_from(scene); });
  std::vector<std::pair<std::string, std::string>> ca, cb;
  auto bytes_of = [](std::vector<std::pair<std::string, std::string>>& out) {
    return [&out](const std::string& name, const auto& x) {
      out.emplace_back(name, std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(x[0])));
    };
  };
  visit_model(a.model, bytes_of(ca));
  visit_model(b.model, bytes_of(cb));
  ASSERT_EQ(ca.size(), cb.size());
  std::size_t filled = 0;
  for (std::size_t i = 0; i < ca.size(); ++i) {
    EXPECT_TRUE(ca[i].second == cb[i].second) << "model column " << ca[i].first << " differs";
    filled += !ca[i].second.empty();
  }
  EXPECT_GT(filled, 35u) << "the scene fills too few columns for the comparison to mean much";
  for (const auto& c : differing_columns(a.state, b.state)) ADD_FAILURE() << "initial state column " << c << " differs";
  // The draws took place: the joints' strengths are not all the material's.
  std::size_t drawn = 0;
  for (double f : a.model.joints.f_t) drawn += f != 45e6;
  EXPECT_GT(drawn, 10u);
}
