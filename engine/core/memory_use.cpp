#include "engine/core/memory_use.h"

#include <malloc.h>
#include <spdlog/fmt/fmt.h>

#include <fstream>

#include "engine/core/model_columns.h"
#include "engine/core/state_columns.h"

namespace shatter {
namespace {

template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}
template <class... V>
std::size_t sum(const V&... v) {
  return (bytes(v) + ... + 0);
}

}  // namespace

MemoryUse component_memory(const Model& m, State& s) {
  MemoryUse u;
  // The model and the state: every column of their tables (engine/core/model_columns.h,
  // state_columns.h), grouped by the first element of its name.
  std::vector<std::pair<std::string, std::size_t>> groups;
  auto add = [&](const std::string& side, const std::string& name, std::size_t b) {
    const std::size_t slash = name.find('/');
    const std::string g = side + (slash == std::string::npos ? std::string("counters") : name.substr(0, slash));
    for (auto& [k, v] : groups)
      if (k == g) {
        v += b;
        return;
      }
    groups.emplace_back(g, b);
  };
  visit_model(m, [&](const std::string& name, const auto& x) { add("model: ", name, bytes(x)); });
  visit_state(s, [&](const std::string& name, auto& x) {
    if constexpr (requires { x.size(); }) add("state: ", name, x.size() * sizeof(x[0]));
    else add("state: ", name, sizeof(x));
  });
  for (auto& g : groups) u.parts.push_back(g);
  u.parts.emplace_back("state: derived (not checkpointed)", sum(s.contact.quiet, s.joints.softening));
  for (const auto& p : u.parts) u.total += p.second;
  return u;
}

std::size_t heap_in_use() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

std::size_t peak_resident() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      std::size_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0;
}

std::string human_bytes(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int k = 0;
  while (b >= 1024 && k < 4) {
    b /= 1024;
    ++k;
  }
  return fmt::format("{:.1f} {}", b, unit[k]);
}

}  // namespace shatter
