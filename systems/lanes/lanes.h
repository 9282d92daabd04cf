#pragma once
// Helpers of the W-lane paths (discrete_crack, elastic, central_difference), on GCC's vector
// extensions: lane l holds entity first + l. Included by the kernel files of systems/lanes/,
// each compiled for one instruction set (CMakeLists.txt), and through systems/lanes/number.h by
// the laws written on a number type. Everything here and in the kernel headers has internal
// linkage, so no function compiled for a wider set can be shared with the rest of the program
// (the linker would be free to keep that copy).
//
// The laws' arithmetic is one template on the number type for both paths (number.h); what
// stays here is the moving of data: loads, gathers, the slot shuffles, the lane masks.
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

// p[0 .. W) = v.
template <int W>
inline void store(double* p, typename Vec<W>::D v) {
  __builtin_memcpy(p, &v, sizeof v);
}

// {a[idx[0]], ..., a[idx[W - 1]]}: element loads, which the compiler inserts into the vector.
// (The hardware gathers, vgatherdpd, measured slower on this project's machine: the elastic
// kernel 1.28x, the 4-lane joint kernel 1.27x; docs/performance-history.md.)
template <int W>
inline typename Vec<W>::D gather(const double* a, const uint32_t* idx) {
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

// The slots of W entities with 4 slots each, p[0 .. 4W): G[n] = {p[n], p[4 + n], ...} (slot n
// of every lane's entity), by contiguous loads and shuffles.
template <int W>
inline void load_quads(const double* p, typename Vec<W>::D G[4]) {
  using D = typename Vec<W>::D;
  using M = typename Vec<W>::M;
  D in[4];
  for (int m = 0; m < 4; ++m) in[m] = load<W>(p + W * m);
  if constexpr (W == 8) {
    const D P = __builtin_shuffle(in[0], in[1], M{0, 4, 8, 12, 1, 5, 9, 13});
    const D Q = __builtin_shuffle(in[0], in[1], M{2, 6, 10, 14, 3, 7, 11, 15});
    const D R = __builtin_shuffle(in[2], in[3], M{0, 4, 8, 12, 1, 5, 9, 13});
    const D S = __builtin_shuffle(in[2], in[3], M{2, 6, 10, 14, 3, 7, 11, 15});
    G[0] = __builtin_shuffle(P, R, M{0, 1, 2, 3, 8, 9, 10, 11});
    G[1] = __builtin_shuffle(P, R, M{4, 5, 6, 7, 12, 13, 14, 15});
    G[2] = __builtin_shuffle(Q, S, M{0, 1, 2, 3, 8, 9, 10, 11});
    G[3] = __builtin_shuffle(Q, S, M{4, 5, 6, 7, 12, 13, 14, 15});
  } else if constexpr (W == 4) {
    const D P = __builtin_shuffle(in[0], in[1], M{0, 4, 1, 5});
    const D Q = __builtin_shuffle(in[0], in[1], M{2, 6, 3, 7});
    const D R = __builtin_shuffle(in[2], in[3], M{0, 4, 1, 5});
    const D S = __builtin_shuffle(in[2], in[3], M{2, 6, 3, 7});
    G[0] = __builtin_shuffle(P, R, M{0, 1, 4, 5});
    G[1] = __builtin_shuffle(P, R, M{2, 3, 6, 7});
    G[2] = __builtin_shuffle(Q, S, M{0, 1, 4, 5});
    G[3] = __builtin_shuffle(Q, S, M{2, 3, 6, 7});
  } else {
    static_assert(W == 2);
    G[0] = __builtin_shuffle(in[0], in[2], M{0, 2});
    G[1] = __builtin_shuffle(in[0], in[2], M{1, 3});
    G[2] = __builtin_shuffle(in[1], in[3], M{0, 2});
    G[3] = __builtin_shuffle(in[1], in[3], M{1, 3});
  }
}

// The inverse of load_quads: p[4 l + n] = F[n][l] for the W lanes, by shuffles and
// contiguous stores.
template <int W>
inline void store_quads(const typename Vec<W>::D F[4], double* p) {
  using D = typename Vec<W>::D;
  using M = typename Vec<W>::M;
  D out[4];
  if constexpr (W == 8) {
    const D lo01 = __builtin_shuffle(F[0], F[1], M{0, 8, 1, 9, 2, 10, 3, 11});
    const D hi01 = __builtin_shuffle(F[0], F[1], M{4, 12, 5, 13, 6, 14, 7, 15});
    const D lo23 = __builtin_shuffle(F[2], F[3], M{0, 8, 1, 9, 2, 10, 3, 11});
    const D hi23 = __builtin_shuffle(F[2], F[3], M{4, 12, 5, 13, 6, 14, 7, 15});
    out[0] = __builtin_shuffle(lo01, lo23, M{0, 1, 8, 9, 2, 3, 10, 11});
    out[1] = __builtin_shuffle(lo01, lo23, M{4, 5, 12, 13, 6, 7, 14, 15});
    out[2] = __builtin_shuffle(hi01, hi23, M{0, 1, 8, 9, 2, 3, 10, 11});
    out[3] = __builtin_shuffle(hi01, hi23, M{4, 5, 12, 13, 6, 7, 14, 15});
  } else if constexpr (W == 4) {
    const D lo01 = __builtin_shuffle(F[0], F[1], M{0, 4, 1, 5});
    const D hi01 = __builtin_shuffle(F[0], F[1], M{2, 6, 3, 7});
    const D lo23 = __builtin_shuffle(F[2], F[3], M{0, 4, 1, 5});
    const D hi23 = __builtin_shuffle(F[2], F[3], M{2, 6, 3, 7});
    out[0] = __builtin_shuffle(lo01, lo23, M{0, 1, 4, 5});
    out[1] = __builtin_shuffle(lo01, lo23, M{2, 3, 6, 7});
    out[2] = __builtin_shuffle(hi01, hi23, M{0, 1, 4, 5});
    out[3] = __builtin_shuffle(hi01, hi23, M{2, 3, 6, 7});
  } else {
    static_assert(W == 2);
    out[0] = __builtin_shuffle(F[0], F[1], M{0, 2});
    out[1] = __builtin_shuffle(F[2], F[3], M{0, 2});
    out[2] = __builtin_shuffle(F[0], F[1], M{1, 3});
    out[3] = __builtin_shuffle(F[2], F[3], M{1, 3});
  }
  for (int m = 0; m < 4; ++m) store<W>(p + W * m, out[m]);
}

// W entities with 3 slots each: p[3 l + n] = V[n][l], by shuffles and contiguous stores.
template <int W>
inline void store_triples(const typename Vec<W>::D V[3], double* p) {
  using D = typename Vec<W>::D;
  using M = typename Vec<W>::M;
  D out[3];
  if constexpr (W == 8) {
    out[0] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{0, 8, 0, 1, 9, 0, 2, 10}), V[2],
                               M{0, 1, 8, 3, 4, 9, 6, 7});
    out[1] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{0, 3, 11, 0, 4, 12, 0, 5}), V[2],
                               M{10, 1, 2, 11, 4, 5, 12, 7});
    out[2] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{13, 0, 6, 14, 0, 7, 15, 0}), V[2],
                               M{0, 13, 2, 3, 14, 5, 6, 15});
  } else if constexpr (W == 4) {
    out[0] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{0, 4, 0, 1}), V[2], M{0, 1, 4, 3});
    out[1] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{5, 0, 2, 6}), V[2], M{0, 5, 2, 3});
    out[2] = __builtin_shuffle(__builtin_shuffle(V[0], V[1], M{0, 3, 7, 0}), V[2], M{6, 1, 2, 7});
  } else {
    static_assert(W == 2);
    out[0] = __builtin_shuffle(V[0], V[1], M{0, 2});
    out[1] = __builtin_shuffle(V[2], V[0], M{0, 3});
    out[2] = __builtin_shuffle(V[1], V[2], M{1, 3});
  }
  for (int m = 0; m < 3; ++m) store<W>(p + W * m, out[m]);
}

// p[0 .. W) += v.
template <int W>
inline void add_to(double* p, typename Vec<W>::D v) {
  store<W>(p, load<W>(p) + v);
}

}  // namespace
}  // namespace shatter::lanes
