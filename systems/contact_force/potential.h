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

// Where the boxes overlap (a cracked ply's neighbours across a broken joint, fragments close by:
// about half of such pairs late in the beam carry no force), the two triangles apart along one
// of their six edge normals by more than 1e-6 of their longest edge (a separating axis): no
// edge point of one lies in the other, and the pair carries no normal force. The margin stands
// about 1e6 times above the round-off of the clip's barycentric coordinates, so a pair it
// passes is one the clip would give nothing (Contact.SeparatedPairsLeftOutGiveTheSameForces).
inline bool triangles_apart(const double px[6], const double py[6]) {
  double longest = 0;  // the longest edge's length squared
  for (int t = 0; t < 6; t += 3)
    for (int e = 0; e < 3; ++e) {
      const int p = t + e, q = t + (e + 1) % 3;
      longest = std::max(longest, (px[q] - px[p]) * (px[q] - px[p]) + (py[q] - py[p]) * (py[q] - py[p]));
    }
  for (int t = 0; t < 6; t += 3)
    for (int e = 0; e < 3; ++e) {
      const int p = t + e, q = t + (e + 1) % 3;
      const double nx = py[q] - py[p], ny = px[p] - px[q];  // the edge's normal times its length
      double lo0 = nx * px[0] + ny * py[0], hi0 = lo0, lo1 = nx * px[3] + ny * py[3], hi1 = lo1;
      for (int k = 1; k < 3; ++k) {
        const double d0 = nx * px[k] + ny * py[k], d1 = nx * px[3 + k] + ny * py[3 + k];
        lo0 = std::min(lo0, d0), hi0 = std::max(hi0, d0);
        lo1 = std::min(lo1, d1), hi1 = std::max(hi1, d1);
      }
      const double gap = std::max(lo1 - hi0, lo0 - hi1);  // times the edge's length
      if (gap > 0 && gap * gap > 1e-12 * longest * (nx * nx + ny * ny)) return true;
    }
  return false;
}

// Normal contact forces of one triangle pair (positions of the 3 + 3 nodes, counter-
// clockwise), both roles; f[0..2] on the first triangle's nodes, f[3..5] on the second's.
// Returns the length of boundary inside the other triangle (m).
double pair_normal_force(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]);
// The same with every edge taken through the clip (the oracle of the outside-edge skip).
double pair_normal_force_every_edge(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]);

}  // namespace shatter
