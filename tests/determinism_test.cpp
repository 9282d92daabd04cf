// Determinism: the same scene on 1 and 2 threads, and a rerun, gives bitwise identical
// datasets. On a mismatch the test names the dataset.
#include <gtest/gtest.h>

#include <filesystem>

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
