// The 4-lane kernels, compiled for AVX2 (-mavx2 on this file alone, CMakeLists.txt);
// lane_width() sends work here only on a CPU that has it.
#include "systems/integrator/central_difference_lanes.h"
#include "systems/internal_force/elastic_lanes.h"
#include "systems/internal_force/viscous_midpoint_lanes.h"
#include "systems/joint_law/crack_lanes.h"

namespace shatter {

extern const LaneKernels lanes_w4 = {crack_pre_peak<4>, elastic_plain<4>, integrate_nodes<4>, midpoint_plain<4>};

}  // namespace shatter
