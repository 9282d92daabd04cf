#pragma once
// gather's 8-lane kernel (systems/lanes/kernels.h; AVX-512 F only, the masked gathers): nodes
// first .. first + 7 together, lane l summing node first + l's slots in incidence order, a
// lane whose node has no slot left keeping its sum (a masked add, never + 0), so each lane
// adds what gather_nodes adds in its order. Included only by systems/lanes/kernels_w8.cpp.
#include "systems/lanes/kernels.h"
#include "systems/lanes/lanes.h"

namespace shatter {
namespace {

#if defined(__AVX512F__)
// Adds to (sx, sy) lane l's slots slot[o0[l] .. o1[l]) of (vx, vy), in order.
inline void sum_slots8(__m256i o0, __m256i o1, const uint32_t* slot, const double* vx, const double* vy,
                       __m512d& sx, __m512d& sy) {
  const __m256i count = _mm256_sub_epi32(o1, o0);
  alignas(32) int32_t c[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(c), count);
  int most = 0;
  for (int l = 0; l < 8; ++l) most = c[l] > most ? c[l] : most;
  const int* base = reinterpret_cast<const int*>(slot);
  for (int i = 0; i < most; ++i) {
    const __m256i live = _mm256_cmpgt_epi32(count, _mm256_set1_epi32(i));
    const __mmask8 m = static_cast<__mmask8>(_mm256_movemask_ps(_mm256_castsi256_ps(live)));
    const __m256i at = _mm256_add_epi32(o0, _mm256_set1_epi32(i));
    const __m256i s = _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, at, live, 4);
    sx = _mm512_mask_add_pd(sx, m, sx, _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, s, vx, 8));
    sy = _mm512_mask_add_pd(sy, m, sy, _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, s, vy, 8));
  }
}

uint32_t gather_sum8(const GatherColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  auto at = [](const uint32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
  uint32_t k = begin;
  for (; k + 8 <= end; k += 8) {
    __m512d sx = _mm512_setzero_pd(), sy = _mm512_setzero_pd();
    sum_slots8(at(c.off + k), at(c.off + k + 1), c.slot, c.sfx, c.sfy, sx, sy);
    if (c.coff) sum_slots8(at(c.coff + k), at(c.coff + k + 1), c.cslot, c.cfx, c.cfy, sx, sy);
    _mm512_storeu_pd(c.fx + k, sx);
    _mm512_storeu_pd(c.fy + k, sy);
  }
  uint32_t left = 0;
  for (; k != end; ++k) rest[left++] = k;
  return left;
}
#endif

}  // namespace
}  // namespace shatter
