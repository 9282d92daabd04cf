// Output: layout of design.md section 6, units on every dataset, the XDMF's references.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "systems/lanes/kernels.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {
std::string run_small(const std::string& name) {
  const std::string path = temp_path(name);
  const std::string extra =
      "[output]\nseries_every = 1.0e-7\nframes_every = 1.0e-6\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.02]\nvelocity = [1.0, 0.0]\n"
      "[[sensors]]\nname = \"RF1\"\npoint = [0.03, 0.01]\nquantities = [\"stress\", \"max_principal_stress\", "
      "\"velocity\", \"acceleration\"]\n";
  World w = world_from(plate_scene(0.05, 0.02, 0.004, 3e-6, extra));
  RunOptions o;
  o.output = path;
  run_simulation(w, o, nullptr);
  return path;
}
}  // namespace

TEST(Output, LayoutUnitsAndSeries) {
  const std::string path = run_small("shatter_output.h5");
  H5File f = H5File::open_read(path);
  for (const char* d : {"/meta/scene", "/mesh/nodes", "/mesh/triangles", "/series/time", "/series/energy/kinetic",
                        "/series/energy/strain", "/series/energy/external_work", "/series/energy/balance_error",
                        "/series/sensors/RF1/stress_xx", "/series/sensors/RF1/max_principal_stress",
                        "/series/sensors/RF1/velocity_x", "/series/sensors/RF1/acceleration_y",
                        "/frames/000000/nodes/position", "/frames/000003/triangles/stress"})
    EXPECT_TRUE(f.exists(d)) << d;
  for (const auto& d : list_datasets(f)) EXPECT_FALSE(f.read_attr_string(d, "units").empty()) << d;
  EXPECT_FALSE(f.read_attr_string("/meta", "git_revision").empty());
  // The lane width the run's kernels took (systems/lanes/kernels.h): this CPU's widest.
  EXPECT_EQ(f.read_attr_double("/meta", "lanes"), lane_width(Lanes::widest));
  const auto t = f.read_doubles("/series/time");
  const auto v = f.read_doubles("/series/sensors/RF1/velocity_x");
  EXPECT_EQ(t.size(), v.size());
  // The last sample is the first step at or after the end time.
  const double dt = t[1] - t[0];
  EXPECT_GE(t.back(), 3e-6 * (1 - 1e-12));
  EXPECT_LT(t.back(), 3e-6 + dt);
  // Energy balance of a driven undamped plate: the central-difference scheme conserves
  // E_kin + E_strain - W exactly for a quadratic stored energy; St Venant-Kirchhoff adds terms
  // of relative size |grad u| ~ v / c ~ 2e-4 here, so the error must stay below 1e-5 of W.
  const auto err = f.read_doubles("/series/energy/balance_error");
  const auto work = f.read_doubles("/series/energy/external_work");
  EXPECT_GT(work.back(), 0);
  for (double e : err) EXPECT_LT(std::abs(e), 1e-5 * work.back());
}

// Every dataset the XDMF references exists with the shape it states.
TEST(Output, XdmfReferencesExistWithStatedShape) {
  const std::string path = run_small("shatter_output_x.h5");
  std::ifstream in(ResultWriter::xdmf_path(path));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  H5File f = H5File::open_read(path);
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*>([^:<]+):([^<]+)</DataItem>");
  std::size_t count = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it) {
    const std::string dims = (*it)[1], file = (*it)[2], ds = (*it)[3];
    EXPECT_EQ(file, std::filesystem::path(path).filename().string());
    ASSERT_TRUE(f.exists(ds)) << ds;
    std::string shape;
    for (auto d : f.shape(ds)) shape += (shape.empty() ? "" : " ") + std::to_string(d);
    EXPECT_EQ(shape, dims) << ds;
    ++count;
  }
  EXPECT_GT(count, 8u);
}
