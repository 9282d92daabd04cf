#include "systems/gather/gather.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/step.h"
#include "systems/lanes/kernels.h"

namespace shatter {

namespace {

// Node k: its slots in incidence order, then its contact slots.
inline void gather_one(const GatherColumns& c, std::size_t k) {
  double sx = 0, sy = 0;
  for (uint32_t i = c.off[k]; i < c.off[k + 1]; ++i) {
    sx += c.sfx[c.slot[i]];
    sy += c.sfy[c.slot[i]];
  }
  if (c.coff)
    for (uint32_t i = c.coff[k]; i < c.coff[k + 1]; ++i) {
      sx += c.cfx[c.cslot[i]];
      sy += c.cfy[c.cslot[i]];
    }
  c.fx[k] = sx;
  c.fy[k] = sy;
}

}  // namespace

void gather_nodes(const Model& model, State& state, std::size_t begin, std::size_t end, Lanes lanes) {
  // Contact pairs have their own slots and incidence list (rebuilt with the pair list).
  const bool has_contact = !state.contact.a.empty();
  const GatherColumns c{.off = model.incidence.offsets.data(),
                        .slot = model.incidence.slots.data(),
                        .sfx = state.slots.fx.data(),
                        .sfy = state.slots.fy.data(),
                        .coff = has_contact ? state.contact.offsets.data() : nullptr,
                        .cslot = state.contact.slots.data(),
                        .cfx = state.contact.fx.data(),
                        .cfy = state.contact.fy.data(),
                        .fx = state.nodes.fx.data(),
                        .fy = state.nodes.fy.data()};
  const LaneKernels* kernels = lane_kernels(lane_width(lanes));
  const GatherKernel kernel = kernels ? kernels->gather : nullptr;
  if (!kernel) {
    for (std::size_t k = begin; k != end; ++k) gather_one(c, k);
    return;
  }
  through_lanes(kernel, c, static_cast<uint32_t>(begin), static_cast<uint32_t>(end),
                [&](uint32_t k) { gather_one(c, k); });
}

void gather_forces(const Model& model, State& state) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, model.nodes.size(), kNodeGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { gather_nodes(model, state, r.begin(), r.end()); });
}

}  // namespace shatter
