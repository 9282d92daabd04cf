// Memory accounting against the component layouts: a triangle of the model holds five
// 32-bit ids and six doubles (68 bytes), a node four doubles, a body id and a flag (37 bytes);
// and the components live on the heap, so the heap in use covers them.
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/core/memory_use.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

std::size_t part(const MemoryUse& u, const std::string& name) {
  for (const auto& [k, v] : u.parts)
    if (k == name) return v;
  ADD_FAILURE() << "no part " << name;
  return 0;
}

}  // namespace

TEST(MemoryUse, ComponentsMatchTheirLayouts) {
  World w = world_from(plate_scene(0.1, 0.02, 0.004, 1e-5));
  const MemoryUse u = component_memory(w.model, w.state);
  const std::size_t nt = w.model.triangles.size(), nn = w.model.nodes.size();
  std::printf("%zu triangles, %zu nodes: components %zu bytes (%.0f per triangle), heap in use %zu bytes\n", nt, nn,
              u.total, static_cast<double>(u.total) / nt, heap_in_use());
  EXPECT_EQ(part(u, "model: triangles"), 68 * nt);
  EXPECT_EQ(part(u, "model: nodes"), 37 * nn);
  // State positions and velocities: four doubles per node, plus the gathered force (two).
  EXPECT_EQ(part(u, "state: nodes"), 48 * nn);
  std::size_t sum = 0;
  for (const auto& p : u.parts) sum += p.second;
  EXPECT_EQ(sum, u.total);
  // A sanitizer's allocator keeps its own books, which glibc's mallinfo2 does not see
  // (measured 0 under ThreadSanitizer): the heap bound holds for the plain allocator only.
#if !defined(__SANITIZE_THREAD__) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(heap_in_use(), u.total);
#endif
  EXPECT_GT(peak_resident(), u.total);
  EXPECT_EQ(human_bytes(1536.0), "1.5 KiB");
}
