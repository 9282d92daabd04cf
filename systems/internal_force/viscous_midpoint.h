#pragma once
// System `viscous_midpoint`: the elastic triangles' viscous damping at the central velocity
// (time.viscous = "midpoint"), for the materials whose triangles own their nodes (jointed
// glass: every node belongs to one triangle; engine/setup/builder.cpp choose_viscous).
//
// The lagged form (the force phase, elastic.h) takes sigma_v = k_s D(v^{n-1/2}); its stable
// step is 2/omega (sqrt(1 + xi^2) - xi), below the undamped 2/omega wherever the damping is
// high (engine/core/timestep.h). Here the damping force is -C v^n with the central velocity
// v^n = (v^{n-1/2} + v^{n+1/2}) / 2, i.e. central differences with the damping evaluated at
// the step, whose stable step is the undamped 2/omega_max for any C >= 0. Since the triangle
// owns its nodes, (M + h/2 C) v^n = M r with r = v^{n-1/2} + h/2 f / m (f: every other force of
// the step, after the node pass's gather; h the velocity update's step) is the triangle's own 6 x 6
// system. C = A k_s B^T B has rank 3 (B: v -> (D_xx, D_yy, sqrt 2 D_xy); rigid motions are
// its null space), so with equal node masses m (the lumped thirds of the one triangle)
//   D(v^n) = (I + c B B^T)^-1 D(r),   c = h A k_s / (2 m),
// a 3 x 3 solve in strain-rate space, and the force is the viscous force of that strain rate.
// Added to the node forces, the integrator's own update (central_difference.h integrate_node,
// which this system then calls for the three nodes: the integrator's node pass leaves them,
// NodeModel::midpoint, so that their columns are read once, here) gives
// v^{n+1/2} = 2 v^n - v^{n-1/2}. The work it dissipates over the step is dt A k_s D(v^n) : D(v^n),
// the change of kinetic energy it causes at constant dt.
//
// Reads:  nodes.x/y (x^n), nodes.vx/vy (v^{n-1/2}), nodes.fx/fy (after the gather),
//         nodes.mass, triangles.alive. Writes: nodes.fx/fy of its triangles' nodes, then their
//         x/y/vx/vy (and on sample steps the NodeSample columns) as the integrator does,
//         triangles.damping_dissipated; on sample steps it adds the viscous stress to
//         triangles.sxx/syy/sxy (which the elastic system wrote without it).
// Parallel shape: the elastic triangles in parts (the schedule gives each thread the triangles
// of its node part, engine/core/parts.h), or as a parallel_for; a triangle writes only its own
// nodes (no other triangle has them), so the result does not depend on the thread count.
// A constrained node is taken as free in the solve; the supports then set it. The nodes of a
// torn triangle are integrated with the forces they have (the triangle puts none on them).
#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

// On plain steps W triangles at a time in the lanes of a vector (systems/lanes/: the same
// operations, bitwise the same forces).
// `part` as the force systems take theirs (engine/core/parts.h; the schedule gives it the force
// phase's parts, so a thread treats the triangles whose nodes its node part holds).
void viscous_midpoint(const Model& model, State& state, const StepInfo& step, Lanes lanes = Lanes::widest,
                      Part part = {});

// The central velocity's strain rate of one triangle (the law of viscous_midpoint_law.h, for
// tests): the predicted velocities' differences w (r_b - r_a, r_c - r_a; rows x, y) solved
// through (I + c B B^T) in the current shape (edges d = Ds), c = A k_s half, half = h / (2 m).
struct StrainRate {
  double xx, yy, xy;
};
StrainRate midpoint_strain_rate(double d00, double d01, double d10, double d11, double w00, double w01, double w10,
                                double w11, double ks, double half);

}  // namespace shatter
