#pragma once
// System `mooney_rivlin`: internal force of the PVB interlayer's triangles.
//
// Reads:  nodes.x/y/vx/vy, triangles, materials (mu1, mu2, k1, damping, failure stress).
// Writes: slots of its triangles, triangles.sxx/syy/sxy, stretch3, tearing, unstable
//         (sample steps), strain_energy (sample steps), damping_dissipated.
// Parallel shape: parallel_for over the Mooney-Rivlin range; each triangle writes only its
// own slots and columns.
//
// Law (physics.md section 5, the standard decoupled form, not the seed's mixed Eq 7):
//   W = mu1/2 (I1b - 3) + mu2/2 (I2b - 3) + K1/2 (J - 1)^2,  Bb = J^{-2/3} B,
//   sigma = dev[(mu1 + mu2 I1b) Bb - mu2 Bb^2] / J + K1 (J - 1) I   (3 x 3).
// Plane strain: F33 = 1. Plane stress: F33 solves sigma33 = 0 by Newton per element, warm
// started from the last step, and the in-plane forces scale with it (current thickness).
// Tearing: when the largest principal Cauchy stress (in-plane or sigma33) reaches the
// failure stress the triangle is flagged; the fracture update retires it (it then carries
// no stress; its mass stays on its nodes).
// Stability: on sample steps each triangle checks strong ellipticity of the in-plane
// acoustic tensor Q_ik(n) = A_ijkl n_j n_l (A = dP/dF by central differences) over 36
// directions; with mu2 < 0 the seed's fit loses it beyond moderate stretch. The test depends
// only on the principal stretches (isotropy), so a triangle whose squared principal stretches
// lie inside its material's elliptic_cmin/cmax (a square in log-stretch scanned at build,
// with a margin) is counted elliptic without it; only the others run the numerical tangent.
#include <cstdint>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

void mooney_rivlin(const Model& model, State& state, const StepInfo& step, Part part = {});

namespace mr {

struct Params {
  double mu1, mu2, k1;
  bool plane_stress;
};

// In-plane Cauchy stress (s[0] = xx, s[1] = yy, s[2] = xy), sigma33 and the energy per
// reference volume of the in-plane deformation gradient f = (f00, f01, f10, f11).
// For plane stress, `stretch3` is the warm start in and the solved thickness stretch out.
void stress(const Params& p, const double f[4], double& stretch3, double s[3], double& s33, double& energy);

// The same at a given thickness stretch l3 (no solve): sigma33 need not vanish.
void stress_at(const Params& p, const double f[4], double l3, double s[3], double& s33, double& energy);
// sigma33 alone, stress_at's value to the bit (the Newton slope and the root check need no more).
double s33_at(const Params& p, const double f[4], double l3);
// d sigma33 / d l3, analytic.
double s33_slope(const Params& p, const double f[4], double l3);
// The plane-stress solve's root check at l3 is s33_at(l3 + h) > s33_at(l3 - h), h = 1e-7 l3.
// True where s33_slope settles it: 2 h slope exceeds a margin 10^4 times the rounding of the
// two evaluations, so they would compare as greater. The solve takes them only elsewhere.
bool rise_settled_by_slope(const Params& p, const double f[4], double l3);

// True where the tangent stiffness keeps strong ellipticity at f (stretch3 as for stress()).
bool strongly_elliptic(const Params& p, const double f[4], double stretch3);

// A square in log principal stretch, |ln l1|, |ln l2| <= r, inside which strongly_elliptic
// holds, as bounds on the squared stretches: {cmin, cmax} = {exp(-2 r), exp(2 r)}. r is 0.9
// of the largest square found by scanning 72 rays from the undeformed state (steps of 0.02
// in log stretch to a stretch of 4, the first loss bisected). {1, 1} where the undeformed
// state itself is not elliptic.
struct EllipticBounds {
  double cmin, cmax;
};
EllipticBounds elliptic_bounds(const Params& p);

// True where f has positive determinant and both squared principal stretches (eigenvalues
// of F^T F) inside the bounds.
bool within_elliptic_bounds(const double f[4], const EllipticBounds& b);

}  // namespace mr

}  // namespace shatter
