#pragma once
// System `central_difference`: explicit central-difference update of the free nodes,
// velocity then position as in Munjiza's codes:
//   v^{n+1/2} = v^{n-1/2} + dt f^n / m,   x^{n+1} = x^n + dt v^{n+1/2},
// in its variable-step form where dt changes (engine/run/clock.h): the velocity update takes
// t^{n+1/2} - t^{n-1/2} = (dt^{n-1} + dt^n) / 2 (StepInfo::velocity_dt), the position dt^n.
//
// Reads:  nodes.fx/fy, nodes.inv_mass, nodes.constrained, nodes.midpoint. Writes:
//         nodes.x/y/vx/vy of the unconstrained nodes but those the viscous_midpoint system
//         integrates (NodeModel::midpoint); on sample steps the NodeSample columns (x^n, mean
//         velocity, acceleration, kinetic energy m v^{n-1/2}.v^{n+1/2}/2, which is the energy the
//         scheme conserves for linear undamped motion).
// Under subcycling (engine/core/subcycling.h) node k is integrated at the steps its level is due,
// with the velocity step 2^level dt (StepInfo::level), and between them only moved, x += dt v
// (the viscous_midpoint system's nodes too: it integrates them only where they are due).
// Parallel shape: parallel_for over nodes, each node independent. Constrained nodes are
// left to the supports system. On plain steps W nodes at a time in the lanes of a vector
// (systems/lanes/: the same operations, bitwise the same; a constrained node's lane stores
// its own x and v back).
#include <cstddef>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void central_difference(const Model& model, State& state, const StepInfo& step, Lanes lanes = Lanes::widest);

// One node's update, whatever its flags but `constrained` (what the viscous_midpoint system
// calls for the nodes it integrates itself; the node pass leaves those, NodeModel::midpoint).
void integrate_node(const Model& model, State& state, const StepInfo& step, std::size_t k);

// The nodes [begin, end) only (what the schedule's fused node pass calls per block).
void central_difference_nodes(const Model& model, State& state, const StepInfo& step, Lanes lanes, std::size_t begin,
                              std::size_t end);

}  // namespace shatter
