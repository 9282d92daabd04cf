#pragma once
// System `energy` (sample steps only): totals of kinetic and strain energy, damping
// dissipation and external work, from the per-entity columns the other systems keep.
//
// Reads:  sample.kinetic, triangles.strain_energy, triangles.damping_dissipated,
//         joints.work, joints.stored, supports.work_at_sample. Writes: state.energy.
// Parallel shape: parallel_deterministic_reduce with a fixed grain, so the sums are
// bitwise the same for any thread count and on a rerun.
#include <vector>

#include "engine/core/world.h"

namespace shatter {

void sum_energy(const Model& model, State& state);

// The deterministic sum used above (exposed for tests and other systems).
double deterministic_sum(const std::vector<double>& v);

}  // namespace shatter
