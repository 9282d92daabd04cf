// libFuzzer target over the scene parser and validator (and the memory estimate). Any
// input must end in a parsed scene or a SceneError; anything else (a crash, another
// exception, a sanitizer report) is a finding. Build: cmake -DSHATTER_FUZZ=ON with clang++.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shatter::SceneSpec s = shatter::load_scene_text(text, "fuzz.toml");
    shatter::estimate_memory(s);
  } catch (const shatter::SceneError&) {
  }
  return 0;
}
