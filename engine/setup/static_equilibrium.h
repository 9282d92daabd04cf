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
// zero at rest). Its force has a kink at zero overlap: where surfaces touch at zero overlap
// (the beam's plies on the rubber strips of its clamps) a step that opens them leaves the next
// Jacobian without their stiffness (and a strip resting on a ply without support), and the
// step after it closes them by far more than the penalty allows. So the pairs that touch at
// the start are tied: held by a linear spring with the stiffness of their penetration side
// (f = f0 - K du), which the central differences see whole. After a solve the ties in tension
// (pulling their triangles together, which contact cannot) are released to the plain contact
// force and the solve repeats, until no held tie is in tension (a primal active set, at most
// 8 rounds). A released pair that stays at zero overlap keeps its kink: there the solve can
// stall above the tolerance (the mounted beam: 2e-4 to 2e-3 of the start), which the report says.
// What stalls it, measured on ANG-FTG-rs at 4 mm: with every tie held the solve stops at 3e-7
// of its start, the largest forces spread evenly along x over a rubber strip: contact carries
// its normal force only here, so a strip pressed between its channel and a ply, and the
// laminate itself, slide freely along x, and the small net x force of slightly inclined
// normals has no static equilibrium (in the dynamic run friction holds them). A stick spring
// on each held tie (k_t L on the centroids' relative tangential motion) removes that (the solve
// then stops at 1.2e-7, on the laminate's bending at mid-span, a mode softer than the central
// differences resolve, about 1e-7 of a column) but not the stall after the release (8 N/m at
// the channel flanges, where released pairs sit at zero overlap), so it was not kept; nor was
// an open set (released pairs carrying no force during a round, re-tied where pressed), under
// which released pairs sank deep into their neighbours between rounds. The dynamic relaxation
// that follows takes the largest force to about 0.7 N/m in 30,000 steps (1.4e-5 of the start).
// Bodies in `held_bodies` (an impactor that starts moving at t = 0) are held in place as
// obstacles: they are no part of the structure at rest.
//
// This reaches the equilibrium that dynamic relaxation approaches at the rate of the slowest
// mode (a 1 m laminate bending at a period of 10 ms, about 10^6 explicit steps) in a few
// factorisations. Joint damage is reset after every evaluation (only the final state is
// checked against the strength) and the interface laws' history is restored to its state at
// the start before each one, so the path of the iteration leaves no trace.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/world.h"
#include "engine/setup/setup_watch.h"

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
  std::size_t ties = 0;        // contact pairs touching at the start, held by a linear tie
  std::size_t released = 0;    // ties found in tension and released to the plain contact force
  int rounds = 0;              // Newton solves (one per release of ties)
  double residual_contact = 0; // the largest free-node force at the end with the plain contact force, N/m
  bool converged = false;      // residual <= max(tolerance * residual0, round_off) and no held tie in tension
  bool stopped = false;        // ended by the watch's stop request (SetupWatch), not by the solve
};

// Clears the discrete crack joints' damage history (dmax at both ends and the midpoint) and a
// flawless interior's onsets: the static solve and the relaxation keep damage reversible while
// they search (prestress.h).
void reset_crack_damage(const Model& model, State& state);

// Solves for the equilibrium in place (state.nodes.x, y); velocities must be zero. Each round
// stops when the largest free-node force falls below `tolerance` of its start or to
// round-off, when a step no longer lowers it, or after `max_iterations` accepted steps.
// `held_bodies` (per body, may be empty): bodies whose nodes stay where they are. The default 1e-8: the
// round-off of the prestressed tests' forces lies at 1e-9 of the start, and what is left is
// judged by the dynamic relaxation that follows (prestress.h) in terms of motion. `watch`: a
// progress line after each Newton step, and a stop request polled before each.
StaticReport solve_static_equilibrium(const Model& model, State& state, const std::vector<uint8_t>& held_bodies = {},
                                      int max_iterations = 25, double tolerance = 1e-8,
                                      const SetupWatch& watch = {});

}  // namespace shatter
