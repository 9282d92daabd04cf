#pragma once
// Selective mass scaling: added inertia on the few triangles that set the time step.
//
// The explicit step is the smallest of the per-triangle limits (engine/core/timestep.h), and on a
// graded unstructured mesh a handful of small or badly shaped triangles sit far below the
// rest: on the 0.5 mm beam the smallest limit is 0.58 of the median, and 1 % of the glass
// triangles lie below 0.75 of it. A scene may ask for a stable step (`time.mass_scaling =
// { stable_step = ..., max_added_mass = ... }`): every triangle whose limit is below it gets
// the least extra density that lifts its limit to the step, nothing else changes. Stiffness,
// damping (k_s keeps the material's own density), strength and the joint and contact laws are
// untouched; the physics changed is inertia, by the reported amount and where it is reported,
// and the default (no key) is the unscaled model, bit for bit.
//
// The scale f of a triangle is found by bisection on its own limit with density f rho and the
// joint and contact term over f (the node masses scale with f where the triangle owns its
// nodes, as every glass triangle does; elsewhere the nodes are shared and grow by less).
// The node masses are then summed again from the scaled triangles, and the rounds repeat
// until every limit reaches the step (one round where nodes are owned). The builder refuses a
// scene whose added mass exceeds max_added_mass (a fraction of the total mass) and says how
// much the step would need.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

// Scales model.triangles.mass_scale, model.nodes.mass and inv_mass so that every triangle's
// stable-step limit is at least `stable_step`. Stops with `exceeded` set once the added mass
// passes max_added_fraction of the total (the model is then not to be run). Throws
// std::runtime_error if 50 rounds do not reach the step (on shared nodes each round lifts a
// limit only part of the way; the glass owns its nodes and needs one round).
MassScalingReport scale_mass(Model& model, double stable_step, double max_added_fraction);

// One line for check and the run log: the step, the triangles, the added mass by body.
std::string mass_scaling_summary(const MassScalingReport& report, const Bodies& bodies);

// Node masses from the triangles (material density times mass scale, a third of each
// triangle's mass to each of its nodes, summed in triangle order), and their inverses.
void sum_node_masses(Model& model);

}  // namespace shatter
