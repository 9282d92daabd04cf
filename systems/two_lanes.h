#pragma once
// Helpers of the two-lane (SSE2) paths of the force systems (elastic, discrete_crack): lane 0
// holds entity i, lane 1 entity k. Only where the compiler targets SSE2 (the x86-64 baseline);
// elsewhere those paths are not compiled and the one-entity code runs.
#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>

namespace shatter::two_lanes {

// {a[i], a[k]}.
inline __m128d load(const double* a, uint32_t i, uint32_t k) { return _mm_set_pd(a[k], a[i]); }

// Per lane: mask ? yes : no (mask lanes all ones or all zeros, as the comparisons give).
inline __m128d pick(__m128d mask, __m128d yes, __m128d no) {
  return _mm_or_pd(_mm_and_pd(mask, yes), _mm_andnot_pd(mask, no));
}

}  // namespace shatter::two_lanes
#endif
