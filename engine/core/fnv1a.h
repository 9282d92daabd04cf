#pragma once
// FNV-1a 64: a fingerprint of bytes (a checkpoint's mesh, an ensemble's scene text, the golden
// test's datasets). Not a cryptographic hash: it tells apart what differs by accident.
#include <cstddef>
#include <cstdint>

namespace shatter {

inline constexpr uint64_t kFnv1aStart = 1469598103934665603ULL;

// h continued over the n bytes at data.
inline uint64_t fnv1a(uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

}  // namespace shatter
