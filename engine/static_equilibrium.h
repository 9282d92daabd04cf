#pragma once
// Static equilibrium of a world at rest: Newton's method on the out-of-balance nodal force.
//
// Unknowns: the positions of the free nodes. Residual: r(x) = f(x) + m g, the gathered force
// of every force system with velocities zero (no damping, no friction increment) plus the
// body force. The stiffness K = -dr/dx is built by central differences, two evaluations per
// colour and direction: nodes that share no neighbour (a distance-2 colouring of the graph
// of triangles, joints and contact pairs) are perturbed together, so each column is read off
// the rows next to its node alone. Each Newton step solves (K + c M) du = r with a sparse LU
// factorisation; the mass term c M (a pseudo-time step, c = omega_c^2) keeps the free rigid
// motions of unsupported bodies (a free plate, a free impactor) regular, and it damps modes
// slower than omega_c, which a smaller c then removes: c drops tenfold after each step that
// lowers the residual and rises a hundredfold after one that does not (which is then undone).
// Contact acts through its normal force only (the friction spring extends with velocity,
// zero at rest). Its force has a kink at zero overlap, which central differences halve: where
// surfaces touch at zero overlap (the beam's plies on the rubber strips of its clamps) a step
// that closes them meets a stiffness the Jacobian did not have, the residual rises and the
// solve stops unconverged; an active-set treatment of contact is what it lacks there.
//
// This reaches the equilibrium that dynamic relaxation approaches at the rate of the slowest
// mode (a 1 m laminate bending at a period of 10 ms, about 10^6 explicit steps) in a few
// factorisations. Joint damage is reset after every evaluation (only the final state is
// checked against the strength) and the interface laws' history is restored to its state at
// the start before each one, so the path of the iteration leaves no trace.
#include <cstdint>
#include <string>

#include "engine/world.h"

namespace shatter {

struct StaticReport {
  int iterations = 0;          // Newton steps accepted
  int rejected = 0;            // steps that raised the residual (undone, c raised)
  uint64_t evaluations = 0;    // force evaluations in all
  int colours = 0;             // colours of the last Jacobian
  std::size_t unknowns = 0;    // free degrees of freedom
  double residual0 = 0;        // largest free-node force at the start, N/m
  double residual = 0;         // at the end, N/m
  double round_off = 0;        // the residual's floor: 10 x the stiffest diagonal x one ulp of the largest coordinate, N/m
  double seconds = 0;          // wall time
  bool converged = false;      // residual <= max(tolerance * residual0, round_off)
};

// Clears the discrete crack joints' damage history (dmax at both ends and the midpoint): the
// static solve and the relaxation keep damage reversible while they search (prestress.h).
void reset_crack_damage(const Model& model, State& state);

// Solves for the equilibrium in place (state.nodes.x, y); velocities must be zero. Stops
// when the largest free-node force falls below `tolerance` of its start or to round-off, when
// a step no longer lowers it, or after `max_iterations` accepted steps. The default 1e-8: the
// round-off of the prestressed tests' forces lies at 1e-9 of the start, and what is left is
// judged by the dynamic relaxation that follows (prestress.h) in terms of motion.
StaticReport solve_static_equilibrium(const Model& model, State& state, int max_iterations = 25,
                                      double tolerance = 1e-8);

}  // namespace shatter
