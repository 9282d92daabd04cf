#pragma once
// System `gather`: sums every force slot into its node.
//
// Reads:  slots.fx/fy (State), incidence (Model), contact slots and their incidence
//         (State: they change with the pair list). Writes: nodes.fx/fy.
// Parallel shape: parallel_for over nodes; each node adds its own slots in the ascending
// order of the incidence list, so the sum is the same for any thread count (no atomics).
#include <cstddef>
#include <cstdint>

#include "engine/core/world.h"

namespace shatter {

void gather_forces(const Model& model, State& state);

// The nodes [begin, end) only (what the schedule's fused node pass calls per block). Under
// subcycling (engine/core/subcycling.h) only the nodes due at `step`: the others' forces are
// read by no system until their next due step, which gathers them anew.
void gather_nodes(const Model& model, State& state, std::size_t begin, std::size_t end, uint64_t step = 0);

}  // namespace shatter
