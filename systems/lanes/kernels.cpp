#include "systems/lanes/kernels.h"

namespace shatter {

// systems/lanes/kernels_w*.cpp
uint32_t crack_lanes_w2(const CrackColumns&, uint32_t, uint32_t, uint32_t*);
uint32_t elastic_lanes_w2(const ElasticColumns&, uint32_t, uint32_t, uint32_t*);
#if defined(SHATTER_WIDE_LANES)
uint32_t crack_lanes_w4(const CrackColumns&, uint32_t, uint32_t, uint32_t*);
uint32_t elastic_lanes_w4(const ElasticColumns&, uint32_t, uint32_t, uint32_t*);
uint32_t crack_lanes_w8(const CrackColumns&, uint32_t, uint32_t, uint32_t*);
uint32_t elastic_lanes_w8(const ElasticColumns&, uint32_t, uint32_t, uint32_t*);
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

CrackKernel crack_kernel(int width) {
  switch (width) {
    case 2:
      return crack_lanes_w2;
#if defined(SHATTER_WIDE_LANES)
    case 4:
      return crack_lanes_w4;
    case 8:
      return crack_lanes_w8;
#endif
    default:
      return nullptr;
  }
}

ElasticKernel elastic_kernel(int width) {
  switch (width) {
    case 2:
      return elastic_lanes_w2;
#if defined(SHATTER_WIDE_LANES)
    case 4:
      return elastic_lanes_w4;
    case 8:
      return elastic_lanes_w8;
#endif
    default:
      return nullptr;
  }
}

}  // namespace shatter
