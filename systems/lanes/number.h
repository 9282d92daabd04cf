#pragma once
// The number type the laws are written on: double (the one-entity path) or a W-lane vector
// lanes::Vec<W>::D (the lane kernels of systems/lanes/). A law's arithmetic written once as a
// template on R runs in both paths, so a lane's result is the one-entity result by
// construction: IEEE +, -, *, / and sqrt round the same in every lane, -ffp-contract=off keeps
// the compiler from fusing, and GCC's vector extensions take a scalar operand as that value in
// every lane. A branch becomes a select, `c ? a : b`, which GCC's vectors take lane by lane
// (both sides computed) and a double as the branch itself.
//
// Internal linkage, as everything in systems/lanes/lanes.h: the kernel files compile these
// for a wider instruction set, and no such copy may be shared with the rest of the program.
#include <cmath>
#include <type_traits>

#include "systems/lanes/lanes.h"

namespace shatter::num {
namespace {

template <class R>
inline constexpr bool kScalar = std::is_same_v<R, double>;

// The number of lanes of R (1 for double).
template <class R>
inline constexpr int kWidth = static_cast<int>(sizeof(R) / sizeof(double));

// v in every lane.
template <class R>
inline R constant(double v) {
  if constexpr (kScalar<R>)
    return v;
  else
    return lanes::splat<kWidth<R>>(v);
}

template <class R>
inline R root(R v) {
  if constexpr (kScalar<R>)
    return std::sqrt(v);
  else
    return lanes::sqrt<kWidth<R>>(v);
}

// |v| (the sign bit cleared, as std::fabs).
template <class R>
inline R magnitude(R v) {
  if constexpr (kScalar<R>)
    return std::fabs(v);
  else
    return lanes::abs<kWidth<R>>(v);
}

}  // namespace
}  // namespace shatter::num
