#include "systems/gather/gather.h"
#include "engine/core/subcycling.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/step.h"

namespace shatter {

void gather_nodes(const Model& model, State& state, std::size_t begin, std::size_t end, uint64_t step) {
  const uint32_t* off = model.incidence.offsets.data();
  const uint32_t* slot = model.incidence.slots.data();
  const double* sfx = state.slots.fx.data();
  const double* sfy = state.slots.fy.data();
  double* fx = state.nodes.fx.data();
  double* fy = state.nodes.fy.data();
  // Contact pairs have their own slots and incidence list (rebuilt with the pair list).
  const bool has_contact = !state.contact.a.empty();
  const uint32_t* coff = state.contact.offsets.data();
  const uint32_t* cslot = state.contact.slots.data();
  const double* cfx = state.contact.fx.data();
  const double* cfy = state.contact.fy.data();
  const uint8_t* level = model.nodes.level.empty() ? nullptr : model.nodes.level.data();
  for (std::size_t k = begin; k != end; ++k) {
    if (level && !due(level[k], step)) continue;  // subcycling: its force is read only where it is due
    double sx = 0, sy = 0;
    for (uint32_t i = off[k]; i < off[k + 1]; ++i) {
      sx += sfx[slot[i]];
      sy += sfy[slot[i]];
    }
    if (has_contact)
      for (uint32_t i = coff[k]; i < coff[k + 1]; ++i) {
        sx += cfx[cslot[i]];
        sy += cfy[cslot[i]];
      }
    fx[k] = sx;
    fy[k] = sy;
  }
}

void gather_forces(const Model& model, State& state) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, model.nodes.size(), kNodeGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { gather_nodes(model, state, r.begin(), r.end()); });
}

}  // namespace shatter
