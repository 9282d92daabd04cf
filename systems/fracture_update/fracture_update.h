#pragma once
// System `fracture_update`: retires the joints whose law reported failure this step, and
// the triangles whose tearing criterion was met (they carry no stress from the next step;
// their mass stays on their nodes).
//
// Reads:  joints.failing, joints.onset, triangles.tearing, nodes.x/y. Writes: joints.broken,
//         joints.unreached and joints.onset (a flawless interior: the neighbours of a joint
//         whose damage began this step are reached, discrete_crack.h), triangles.alive, events.
// Serial, in ascending id (triangles, then joints), after the integrator: the joint laws only set candidate
// bits in parallel, so topology changes here happen in one fixed order (bitwise the same
// for any thread count), and never while a kernel iterates.
#include <cstdint>
#include <vector>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void fracture_update(const Model& model, State& state, const StepInfo& step);

// Fragment id per triangle: union-find over the intact joints (and over shared nodes of
// bodies that do not crack, which stay in one piece); ids are the smallest triangle id of
// each fragment, so they are deterministic.
std::vector<uint32_t> fragments(const Model& model, const State& state);

}  // namespace shatter
