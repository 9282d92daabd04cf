#include "systems/lanes/kernels.h"

namespace shatter {

// systems/lanes/kernels_w*.cpp
extern const LaneKernels lanes_w2;
#if defined(SHATTER_WIDE_LANES)
extern const LaneKernels lanes_w4, lanes_w8;
#endif

namespace {

// The widest kernels this CPU runs (libgcc's cpuid check includes the OS's saving of the
// wide registers).
int widest() {
#if defined(SHATTER_WIDE_LANES)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return 8;
  if (__builtin_cpu_supports("avx2")) return 4;
#endif
  return 2;
}

}  // namespace

int lane_width(Lanes lanes) {
  static const int cpu = widest();  // constant for the process: a property of the machine
  switch (lanes) {
    case Lanes::one:
      return 1;
    case Lanes::two:
      return 2;
    case Lanes::four:
      return cpu < 4 ? cpu : 4;
    case Lanes::eight:
    case Lanes::widest:
      break;
  }
  return cpu;
}

const LaneKernels* lane_kernels(int width) {
  switch (width) {
    case 2:
      return &lanes_w2;
#if defined(SHATTER_WIDE_LANES)
    case 4:
      return &lanes_w4;
    case 8:
      return &lanes_w8;
#endif
    default:
      return nullptr;
  }
}

}  // namespace shatter
