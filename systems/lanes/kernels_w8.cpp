// The 8-lane kernels, compiled for AVX-512 F and DQ (-mavx512f -mavx512dq on this file alone, CMakeLists.txt);
// lane_width() sends work here only on a CPU that has it.
#include "systems/internal_force/elastic_lanes.h"
#include "systems/joint_law/crack_lanes.h"

namespace shatter {

uint32_t crack_lanes_w8(const CrackColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  return crack_pre_peak<8>(c, begin, end, rest);
}

uint32_t elastic_lanes_w8(const ElasticColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  return elastic_damped<8>(c, begin, end, rest);
}

}  // namespace shatter
