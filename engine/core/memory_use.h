#pragma once
// What a world occupies: the bytes of every component column (model and state, by
// component), and the process's own figures (heap in use, peak resident set) as a check that
// nothing large lives outside the components.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

struct MemoryUse {
  std::vector<std::pair<std::string, std::size_t>> parts;  // component group, bytes
  std::size_t total = 0;
};

// Bytes of the columns (size, not capacity: what the entities need) of every component.
MemoryUse component_memory(const Model& model, State& state);
// Heap in use by the process now (malloc'd and mmap'd blocks), bytes.
std::size_t heap_in_use();
// Peak resident set of the process (VmHWM), bytes; 0 where /proc is not readable.
std::size_t peak_resident();
// "12.3 MiB".
std::string human_bytes(double bytes);

}  // namespace shatter
