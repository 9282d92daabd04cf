#pragma once
// System `potential_contact`: Munjiza's potential-based contact force with Coulomb friction
// (physics.md section 6, seed Eqs 1-3).
//
// Reads:  nodes.x/y/vx/vy, triangles, contact laws, the pair list. Writes: the pairs' slots
//         (6 per pair), friction slip, spring energy, normal and friction work.
// Parallel shape: parallel_for over pairs; each pair writes only its own slots and state.
//
// The potential of a triangle is phi = 3 min_k (A_k / A) (0 on the boundary, 1 at the
// centroid). For each pair both roles are taken: every edge of the contactor is clipped to
// the target; along the clipped part phi_target is piecewise linear (the minimum of three
// linear barycentric functions), so each piece is integrated exactly with Simpson's rule.
// The force -p_n phi n dGamma (n the edge's outward normal) goes to the edge's two nodes by
// the first moment and its reaction to the target's three nodes by barycentric weights.
// Friction: an elastic tangential spring on the pair's accumulated relative slip, capped at
// mu |F_n| (Coulomb, elastic-perfectly-plastic), stiffness k_t = tangential_penalty / h
// (h the mean size of the two triangles) per unit length of the contact boundary. It acts
// along the tangent of the pair's normal force, on the nodes in the normal force's shares.
#include <algorithm>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void potential_contact(const Model& model, State& state, const StepInfo& step, Part part = {});

// The two triangles' bounding boxes (the 3 + 3 nodes) apart by more than 1e-9 of their size:
// no edge point of one can lie in the other, and the pair carries no normal force.
// (Inline: the pair loop takes it for every pair.)
inline bool boxes_apart(const double px[6], const double py[6]) {
  const double ax0 = std::min({px[0], px[1], px[2]}), ax1 = std::max({px[0], px[1], px[2]});
  const double ay0 = std::min({py[0], py[1], py[2]}), ay1 = std::max({py[0], py[1], py[2]});
  const double bx0 = std::min({px[3], px[4], px[5]}), bx1 = std::max({px[3], px[4], px[5]});
  const double by0 = std::min({py[3], py[4], py[5]}), by1 = std::max({py[3], py[4], py[5]});
  const double gap = 1e-9 * std::max({ax1 - ax0, ay1 - ay0, bx1 - bx0, by1 - by0});
  return ax1 + gap < bx0 || bx1 + gap < ax0 || ay1 + gap < by0 || by1 + gap < ay0;
}

// Normal contact forces of one triangle pair (positions of the 3 + 3 nodes, counter-
// clockwise), both roles; f[0..2] on the first triangle's nodes, f[3..5] on the second's.
// Returns the length of boundary inside the other triangle (m).
double pair_normal_force(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]);
// The same with every edge taken through the clip (the oracle of the outside-edge skip).
double pair_normal_force_every_edge(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]);

}  // namespace shatter
