// The reference (docs/reference.md) against what the loader accepts and the writer writes:
// every key of every kind of table in the loader's key table has its row in that table's
// section, and every dataset of a result with every optional part (fracture, tearing, a
// Mooney-Rivlin layer, an interface, contact, a probe, a sensor, gravity) has its row.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "engine/io/hdf5_file.h"
#include "engine/run/simulation.h"
#include "engine/setup/scene_detail.h"
#include "tests/builders.h"

namespace shatter {
namespace {

std::string reference() {
  std::ifstream f(std::string(SHATTER_SOURCE_DIR) + "/docs/reference.md");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Section heading "### `PATTERN`" -> the keys of its rows "| `key` |".
std::map<std::string, std::set<std::string>> documented_keys(const std::string& text) {
  std::map<std::string, std::set<std::string>> out;
  std::istringstream in(text);
  std::string line, section;
  const std::regex heading(R"(^### `([^`]*)`)"), row(R"(^\| `([^`]+)` \|)");
  std::smatch m;
  for (; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) section = "?";  // a part of its own (the datasets)
    if (std::regex_search(line, m, heading)) section = m[1] == "(top level)" ? "" : std::string(m[1]);
    else if (line.rfind("### ", 0) == 0) section = "?";
    if (std::regex_search(line, m, row) && section != "?") out[section].insert(m[1]);
  }
  return out;
}

TEST(Reference, EveryKeyOfTheLoaderIsDocumentedInItsTable) {
  const auto doc = documented_keys(reference());
  std::size_t keys = 0;
  for (const auto& [pattern, allowed] : detail::table_keys()) {
    ASSERT_TRUE(doc.count(pattern)) << "docs/reference.md has no section ### `" << (pattern.empty() ? "(top level)" : pattern) << "`";
    for (const auto& k : allowed) {
      EXPECT_TRUE(doc.at(pattern).count(k)) << "docs/reference.md: `" << k << "` missing from ### `" << pattern << "`";
      ++keys;
    }
    for (const auto& k : doc.at(pattern))
      EXPECT_NE(std::find(allowed.begin(), allowed.end(), k), allowed.end())
          << "docs/reference.md documents `" << k << "` in ### `" << pattern << "`, which the loader refuses";
  }
  EXPECT_GT(keys, 80u);
}

TEST(Reference, EveryDatasetOfARichResultIsDocumented) {
  const std::string scene =
      std::string("[time]\nend = 4e-6\n[output]\nseries_every = 1e-7\nframes_every = 2e-6\n") +
      "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[materials.glass.fracture.strength]\nmodulus = 6.0\nscale = 5e7\nreference = 0.01\n"
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nfailure_stress = 25e6\n"
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.02, 0.01] }\n"
      "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.01], max = [0.02, 0.012] }\n"
      "[[interfaces]]\nbetween = [\"plate\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.02, 0.0]\nvelocity = [0.0, -1.5]\n"
      "[[sensors]]\nname = \"s\"\npoint = [0.01, 0.005]\nquantities = [\"stress\", \"max_principal_stress\", "
      "\"velocity\", \"acceleration\"]\n"
      "[contact]\npairs = \"all\"\nfriction = 0.2\n"
      "[[probes]]\nname = \"p\"\nbetween = [\"plate\", \"pvb\"]\n"
      "[[probes]]\nname = \"q\"\nkind = \"section_force\"\nbody = \"pvb\"\nabove = 0.011\ncutoff = 2e6\n"
      "[gravity]\nacceleration = [0.0, -9.81]\n";
  World w = testing::world_from(scene);
  RunOptions o;
  o.output = testing::temp_path("reference.h5");
  run_simulation(w, o, nullptr);
  const std::string text = reference();
  H5File f = H5File::open_read(o.output);
  const std::regex frame(R"(/frames/\d{6}/)");
  std::size_t checked = 0;
  for (std::string d : list_datasets(f)) {
    d = std::regex_replace(d, frame, "/frames/NNNNNN/");
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"/sensors/s/", "/sensors/NAME/"},
                                   {"/probes/p/", "/probes/NAME/"}, {"/probes/q/", "/probes/NAME/"}, {"/interfaces/plate-pvb/", "/interfaces/A-B/"}})
      if (auto at = d.find(from); at != std::string::npos) d.replace(at, from.size(), to);
    EXPECT_NE(text.find("| `" + d + "` |"), std::string::npos) << "docs/reference.md: dataset " << d << " missing";
    ++checked;
  }
  EXPECT_GT(checked, 50u);
}

}  // namespace
}  // namespace shatter
