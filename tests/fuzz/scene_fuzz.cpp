// libFuzzer target over the scene parser and validator, the --set override parser and the
// continuation check (physics_difference), and the memory estimate. An input is a scene,
// optionally followed by a line "#--set" and one KEY=VALUE override per line. Any input must
// end in a parsed scene or a SceneError; anything else (a crash, another exception, a
// sanitizer report) is a finding. Build: cmake -DSHATTER_FUZZ=ON with clang++.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "engine/setup/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find("\n#--set\n");
  const std::string text = input.substr(0, split);
  std::vector<std::string> sets;
  if (split != std::string::npos) {
    std::istringstream rest(input.substr(split + 8));
    for (std::string line; std::getline(rest, line);) sets.push_back(line);
  }
  try {
    const shatter::SceneSpec s = shatter::load_scene_text(text, "fuzz.toml", sets);
    shatter::estimate_memory(s);
    shatter::physics_difference(text, s.text);
  } catch (const shatter::SceneError&) {
  }
  return 0;
}
