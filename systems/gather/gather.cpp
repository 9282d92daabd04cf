#include "systems/gather/gather.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/step.h"

namespace shatter {

void gather_forces(const Model& model, State& state) {
  const uint32_t* off = model.incidence.offsets.data();
  const uint32_t* slot = model.incidence.slots.data();
  const double* sfx = state.slots.fx.data();
  const double* sfy = state.slots.fy.data();
  double* fx = state.nodes.fx.data();
  double* fy = state.nodes.fy.data();
  const std::size_t n = model.nodes.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kNodeGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      double sx = 0, sy = 0;
      for (uint32_t i = off[k]; i < off[k + 1]; ++i) {
        sx += sfx[slot[i]];
        sy += sfy[slot[i]];
      }
      fx[k] = sx;
      fy[k] = sy;
    }
  });
}

}  // namespace shatter
