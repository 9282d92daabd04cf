// The layer check (tools/check_layers.py, run on every build): the project's own tree passes,
// and an include that reaches upward from each layer is named with its file and line.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/builders.h"

namespace shatter {
namespace {

namespace fs = std::filesystem;

int check_layers(const std::string& root, const std::string& out) {
  const std::string cmd = "python3 " + std::string(SHATTER_SOURCE_DIR) + "/tools/check_layers.py " + root + " 2> " + out;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Layers, TheProjectPasses) {
  const std::string out = testing::temp_path("layers_ok.txt");
  EXPECT_EQ(check_layers(SHATTER_SOURCE_DIR, out), 0) << read(out);
}

TEST(Layers, AnUpwardIncludeIsNamed) {
  const fs::path root = testing::temp_path("layers_tree");
  fs::remove_all(root);
  const std::pair<const char*, const char*> cases[] = {
      {"components/a.h", "engine/core/world.h"},   {"engine/core/b.h", "systems/gather/gather.h"},
      {"systems/x/c.cpp", "engine/io/output.h"},   {"engine/io/d.cpp", "engine/run/schedule.h"},
      {"engine/run/e.cpp", "engine/setup/builder.h"}, {"engine/setup/f.cpp", "apps/common/run_scene.h"},
      {"engine/core/g.cpp", "gitinfo.h"}};
  for (const auto& [file, include] : cases) {
    fs::create_directories((root / file).parent_path());
    std::ofstream(root / file) << "#pragma once\n\n#include \"" << include << "\"\n";
  }
  // Includes that stay in or below their layer are fine.
  fs::create_directories(root / "engine/run");
  std::ofstream(root / "engine/run/ok.cpp") << "#include \"engine/io/output.h\"\n#include \"systems/gather/gather.h\"\n";
  const std::string out = testing::temp_path("layers_bad.txt");
  EXPECT_EQ(check_layers(root.string(), out), 1);
  const std::string text = read(out);
  for (const auto& [file, include] : cases)
    EXPECT_NE(text.find(std::string(file) + ":3: includes \"" + include + "\""), std::string::npos) << file << "\n" << text;
  EXPECT_EQ(text.find("ok.cpp"), std::string::npos) << text;
}

}  // namespace
}  // namespace shatter
