#pragma once
// System `elastic`: internal force of constant-strain triangles with finite rotation.
//
// Reads:  nodes.x, nodes.y, nodes.vx, nodes.vy (State); triangles, materials (Model).
// Writes: slots.fx/fy of its triangles (3 per triangle), triangles.sxx/syy/sxy (sample
//         steps, and every step where the material tears), triangles.damping_dissipated, triangles.strain_energy (sample steps),
//         triangles.tearing (where the material has a failure stress). Torn triangles
//         (alive = 0) carry nothing.
// Parallel shape: parallel_for over the triangle range, each triangle writes only its own
// slots and columns, so the result does not depend on the thread count.
//
// Law: St Venant-Kirchhoff, S = lambda tr(E) I + 2 mu E with the Green-Lagrange strain
// E = (F^T F - I)/2 and Cauchy stress sigma = F S F^T / J. It is objective (a rigid
// rotation gives E = 0), linearises to Hooke's law, and is hyperelastic with
// W = A0 (lambda/2 tr(E)^2 + mu E:E), so the energy balance of undamped motion is exact
// up to the integrator's error. (The physics spec's Hooke-on-(B-I)/2 form linearises to
// the same; it was rejected because it has no stored-energy function.) Plane stress uses
// the reduced lambda* = 2 lambda mu/(lambda + 2 mu) of the material table.
// Viscous damping: sigma_v = k_s D, D = sym(L), k_s = 2 h beta sqrt(E rho).
// On plain steps, W triangles without a tearing stress go through the lanes of a vector
// together (systems/lanes/: W = 8, 4 or 2, the widest the CPU has; the same
// operations in the same order, so bitwise the same forces).
#include <cstdint>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

// The constants of a material's in-plane law, derived once at setup (engine/setup/builder.cpp
// fills Materials::lambda, mu and viscous_per_h with them). This system, Mooney-Rivlin's
// viscous term and the step estimate (engine/core/timestep.h) all read those columns.
struct ElasticConstants {
  double lambda;         // Lame lambda, the plane-stress reduced 2 lambda mu / (lambda + 2 mu) where not plane strain, Pa
  double mu;             // shear modulus, Pa
  double viscous_per_h;  // 2 beta sqrt(E rho): k_s = h * this, Pa s/m
};
ElasticConstants prepare_elastic(double young, double poisson, double density, double damping, bool plane_strain);

void elastic_force(const Model& model, State& state, const StepInfo& step, uint32_t begin, uint32_t end,
                   Lanes lanes = Lanes::widest, Part part = {});

}  // namespace shatter
