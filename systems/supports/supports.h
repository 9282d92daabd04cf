#pragma once
// System `supports`: integrates the constrained nodes. Each takes the free update, then
// its constraint rows in order (fixed components to zero, prescribed velocities while
// t < until), then the position update. The constraint's work on the node, the impulse
// m (v - v_free) times the mean velocity of the step, is accumulated as external work
// (see SupportState for how it is split at a sample time).
//
// Reads:  nodes.fx/fy, supports (Model). Writes: nodes.x/y/vx/vy of constrained nodes,
//         supports.external_work/work_at_sample, NodeSample columns of those nodes on sample steps.
// Serial over the constrained nodes (few, and disjoint from the integrator's nodes).
#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void apply_supports(const Model& model, State& state, const StepInfo& step);

}  // namespace shatter
