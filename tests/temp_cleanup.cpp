// At the end of a test process whose tests all passed, its testing::temp_path files and
// folders go (a failed test's are kept to look at). Until 2026-12-25 every run left them in the
// temp folder, a few hundred over the sessions here. Linked into shatter_tests only (the
// benchmarks share tests/builders.cpp without GoogleTest).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace {

class RemoveTempFiles : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    const std::string prefix = "shatter_" + std::to_string(::getpid()) + "_";  // tests/builders.cpp temp_path
    std::error_code ec;
    std::vector<std::filesystem::path> mine;
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path(), ec))
      if (e.path().filename().string().rfind(prefix, 0) == 0) mine.push_back(e.path());
    for (const auto& p : mine) std::filesystem::remove_all(p, ec);
  }
};

[[maybe_unused]] ::testing::Environment* const kRemoveTempFiles =
    ::testing::AddGlobalTestEnvironment(new RemoveTempFiles);

}  // namespace
