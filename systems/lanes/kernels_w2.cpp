// The 2-lane kernels, compiled for the build target (SSE2 on x86-64).
#include "systems/integrator/central_difference_lanes.h"
#include "systems/internal_force/elastic_lanes.h"
#include "systems/internal_force/viscous_midpoint_lanes.h"
#include "systems/joint_law/crack_lanes.h"

namespace shatter {

extern const LaneKernels lanes_w2 = {crack_pre_peak<2>, elastic_plain<2>, integrate_nodes<2>, midpoint_plain<2>};

}  // namespace shatter
