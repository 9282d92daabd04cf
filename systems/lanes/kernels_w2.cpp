// The 2-lane kernels, compiled for the build target (SSE2 on x86-64).
#include "systems/internal_force/elastic_lanes.h"
#include "systems/joint_law/crack_lanes.h"

namespace shatter {

uint32_t crack_lanes_w2(const CrackColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  return crack_pre_peak<2>(c, begin, end, rest);
}

uint32_t elastic_lanes_w2(const ElasticColumns& c, uint32_t begin, uint32_t end, uint32_t* rest) {
  return elastic_damped<2>(c, begin, end, rest);
}

}  // namespace shatter
