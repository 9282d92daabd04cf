#pragma once
// Helpers of the W-lane paths of the force systems (discrete_crack, elastic), on GCC's vector
// extensions: lane l holds entity first + l. Included only by the kernel files of
// systems/lanes/, each compiled for one instruction set (CMakeLists.txt). Everything here and
// in the kernel headers has internal linkage, so no function compiled for a wider set can be
// shared with the rest of the program (the linker would be free to keep that copy).
//
// Each lane does the one-entity code's operations in its order; IEEE +, -, *, / and sqrt
// round the same in every lane width, and -ffp-contract=off keeps the compiler from fusing,
// so a lane's result is bitwise the one-entity result.
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace shatter::lanes {
namespace {

template <int W>
struct Vec {
  typedef double D __attribute__((vector_size(8 * W)));
  typedef int64_t M __attribute__((vector_size(8 * W)));  // comparison results: all ones or zeros
};

template <int W>
inline typename Vec<W>::D splat(double v) {
  typename Vec<W>::D r;
  for (int l = 0; l < W; ++l) r[l] = v;
  return r;
}

// {p[0], ..., p[W - 1]}.
template <int W>
inline typename Vec<W>::D load(const double* p) {
  typename Vec<W>::D r;
  __builtin_memcpy(&r, p, sizeof r);
  return r;
}

// {a[idx[0]], ..., a[idx[W - 1]]} (indices below 2^31: the hardware gathers take int32).
template <int W>
inline typename Vec<W>::D gather(const double* a, const uint32_t* idx) {
#if defined(__AVX512F__)
  if constexpr (W == 8) return _mm512_i32gather_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)), a, 8);
#endif
#if defined(__AVX2__)
  if constexpr (W == 4) return _mm256_i32gather_pd(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)), 8);
#endif
  typename Vec<W>::D r;
  for (int l = 0; l < W; ++l) r[l] = a[idx[l]];
  return r;
}

template <int W>
inline typename Vec<W>::D sqrt(typename Vec<W>::D v) {
#if defined(__AVX512F__)
  if constexpr (W == 8) return _mm512_sqrt_pd(v);
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return _mm256_sqrt_pd(v);
#endif
#if defined(__SSE2__)
  if constexpr (W == 2) return _mm_sqrt_pd(v);
#endif
  typename Vec<W>::D r;
  for (int l = 0; l < W; ++l) r[l] = __builtin_sqrt(v[l]);
  return r;
}

// |v|: the sign bit cleared.
template <int W>
inline typename Vec<W>::D abs(typename Vec<W>::D v) {
  using M = typename Vec<W>::M;
  return (typename Vec<W>::D)((M)v & ~(M{} + INT64_MIN));
}

// Bit l set where lane l of m is all ones.
template <int W>
inline unsigned bits(typename Vec<W>::M m) {
  unsigned b = 0;
  for (int l = 0; l < W; ++l) b |= static_cast<unsigned>(m[l] != 0) << l;
  return b;
}

}  // namespace
}  // namespace shatter::lanes
