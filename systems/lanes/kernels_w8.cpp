// The 8-lane kernels, compiled for AVX-512 F and DQ (-mavx512f -mavx512dq on this file
// alone, CMakeLists.txt); lane_width() sends work here only on a CPU that has it.
#include "systems/integrator/central_difference_lanes.h"
#include "systems/internal_force/elastic_lanes.h"
#include "systems/internal_force/viscous_midpoint_lanes.h"
#include "systems/joint_law/crack_lanes.h"

namespace shatter {

extern const LaneKernels lanes_w8 = {crack_pre_peak<8>, elastic_plain<8>, integrate_nodes<8>, midpoint_plain<8>};

}  // namespace shatter
