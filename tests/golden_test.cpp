// The golden hash: a short run of the beam (ANG-FTG at 4 mm everywhere, 50 us, 2 threads)
// hashed over every dataset but /meta (FNV-1a 64 of each name and its bytes, in name order)
// against the value committed in tests/golden/ANG-FTG-4mm-50us.txt. It changes only with an
// intended change of the physics or of the output, and the commit that changes it says why.
// To print the new value: SHATTER_GOLDEN_PRINT=1 ./build/shatter_tests --gtest_filter=Golden.*
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/core/fnv1a.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "engine/setup/builder.h"
#include "tests/builders.h"

namespace shatter {
namespace {

TEST(Golden, ShortBeamRunMatchesTheCommittedHash) {
  const std::string dir = SHATTER_SOURCE_DIR;
  std::vector<std::string> sets;
  for (const char* b : {"top", "pvb", "bottom", "impactor"}) sets.push_back(std::string("bodies.") + b + ".refine.0.size=0.004");
  for (const char* b : {"top", "pvb", "bottom"}) sets.push_back(std::string("bodies.") + b + ".mesh_size=0.004");
  sets.push_back("time.end=5e-5");
  sets.push_back("output.frames_every=2.5e-5");
  World w = build_world(load_scene_file(dir + "/scenes/lg-beam/ANG-FTG.toml", sets));
  RunOptions o;
  o.threads = 2;
  o.output = testing::temp_path("golden.h5");
  run_simulation(w, o, nullptr);
  H5File f = H5File::open_read(o.output);
  uint64_t h = kFnv1aStart;
  std::size_t n = 0;
  for (const auto& d : list_datasets(f)) {
    if (d.rfind("/meta", 0) == 0) continue;
    const auto bytes = read_raw(f, d);
    h = fnv1a(fnv1a(h, d.data(), d.size()), bytes.data(), bytes.size());
    ++n;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  if (std::getenv("SHATTER_GOLDEN_PRINT")) std::printf("golden hash over %zu datasets: %s\n", n, hex);
  std::ifstream g(dir + "/tests/golden/ANG-FTG-4mm-50us.txt");
  std::string line, committed;
  while (std::getline(g, line))
    if (!line.empty() && line[0] != '#') committed = line.substr(0, 16);
  EXPECT_EQ(std::string(hex), committed) << "the short beam run changed (" << n << " datasets); if intended, "
                                          "commit the new hash with the reason";
  EXPECT_GT(n, 40u);
}

}  // namespace
}  // namespace shatter
