#pragma once
// The stable step of the assembled mesh (time.step_bound = "assembled"), measured rather than
// bounded.
//
// With the viscous force taken at v^{n-1/2}, the central-difference scheme is stable where
//   M - dt^2/4 K - dt/2 C  is positive semi-definite
// (for one mode this is dt = 2/omega (sqrt(1 + xi^2) - xi); tests/assembled_step_test.cpp checks
// the matrix form on random systems). The element estimate (engine/core/timestep.h) is a bound
// on this: element eigenvalues plus the joint and contact row sums, added as numbers (Weyl), the
// element's highest damping paired with a frequency the undamped joints raise. On the beam at a
// 1 mm fine zone it is 1.46 times below the limit of the assembled matrices (6.11e-9 against
// 8.9e-9 s), while the damping itself costs that limit only 1.13 times (1.006e-8 s undamped).
//
// Here the assembled K (small-strain elements in the reference shape, joints by their Simpson
// rows, the contact's row sums as a diagonal: a bound on the contact's stiffness) and C
// (elements) are normalised by the lumped mass, and dt is found where the largest eigenvalue of
// dt^2/4 K + dt/2 C reaches 1: its top vector by power iteration (a fixed start and a fixed
// order: the same bits on any thread count), dt from the quadratic that vector gives, repeated.
// A power iteration approaches the largest eigenvalue from below, so dt comes out a little long:
// it is shortened by the last iterations' relative change (the result's uncertainty) times ten.
// This is a measurement of the reference state, not a bound: the run's check (timestep.h)
// scales each triangle's element limit in its current shape by one gain, this limit over the
// smallest element limit (TriangleModel::step_gain), and lowers dt where deformation shortens
// an element.
#include <cstdint>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

AssembledLimit assembled_limit(const Model& model);  // AssembledLimit: engine/core/world.h

}  // namespace shatter
