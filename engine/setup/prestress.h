#pragma once
// Residual (tempering) stress of heat-strengthened and fully tempered plies.
//
// The field of a ply of thickness t with mid-plane y_m (the body's extent in y), along x:
//   sigma_xx(zeta) = sigma_m (1 - 3 zeta^2),  zeta = 2 (y - y_m) / t in [-1, 1],
// tension sigma_m at the mid-plane, compression 2 sigma_m at both surfaces; its resultant
// force and moment over the section vanish. Elements carry the exact mean of the field over
// each triangle as an initial second Piola-Kirchhoff stress S0; each glass joint carries the
// mean of its two triangles' S0 as an initial traction, held by an initial opening and slip
// on the pre-peak branch of its law (so a prestressed joint has less tensile capacity left in
// the tension core and more under the compressed surfaces). A free ply end cannot carry
// sigma_xx, and a piecewise-constant field is not in discrete balance across slanted edges:
// the builder therefore relaxes the prestressed structure to static equilibrium (dynamic
// relaxation with kinetic damping, fracture off) before t = 0, so nothing moves at the start.
#include <string>

#include "engine/setup/builder.h"
#include "engine/setup/static_equilibrium.h"

namespace shatter {

// Mean of 1 - 3 zeta^2 over a triangle whose vertices have (linear) zeta values z0, z1, z2.
double parabola_mean(double z0, double z1, double z2);

// Fills model.triangles.s0xx and model.joints.o0 / s0 for the bodies with a residual stress
// (leaves them empty when there is none). Throws SceneError when a joint would start failed.
void assign_prestress(const SceneSpec& spec, Model& model);

struct RelaxReport {
  uint64_t steps = 0;
  double kinetic_peak = 0;     // kinetic energy peak of the last relaxation cycle, J/m
  double first_peak = 0;       // kinetic energy peak of the first cycle (the unrelaxed start), J/m
  double imbalance = 0;        // largest free-node force at the end / at the start
  double prestress_energy = 0; // stored energy of the relaxed field, J/m
  // The last peak as a stress amplitude: sqrt(2 E K / A) over the prestressed triangles (the
  // stress of a uniform strain holding the kinetic energy K), and the field's own rms stress
  // sqrt(2 E U / A) for its energy U. K / U = (residual_stress / field_stress)^2.
  double residual_stress = 0;  // Pa
  double field_stress = 0;     // Pa
  bool converged = false;      // two cycles in a row below `tolerance` of the field energy (after 20,000 steps)
  StaticReport newton;         // the static solve before the relaxation
  bool newton_used = false;    // its state is the relaxation's start
  bool stopped = false;        // ended by the watch's stop request: the state is neither relaxed nor usable
};

constexpr uint64_t kRelaxMaxSteps = 200000;  // the relaxation's step cap (the builder's)
constexpr double kRelaxTolerance = 1e-9;     // of the field's energy (the builder's)

// Static equilibrium of the prestressed world (positions only; velocities, counters and
// accumulated works are reset afterwards, and state.energy0 holds the stored energy at t = 0).
// First a static Newton solve (static_equilibrium.h: contact by its normal force only), which
// reaches the equilibrium of every mode, the slowest included; then dynamic relaxation from
// there, which checks it and removes what round-off
// left: kinetic damping (velocities zeroed at every kinetic energy peak); converged when two
// cycles in a row peak below `tolerance` of the field's own energy sum A0 S0^2 / (2 E) once
// 20,000 steps have run (the first short cycles after a stalled static solve are quiet while
// a slower mode builds), a remaining motion whose stress amplitude is sqrt(tolerance) = 3e-5 of the field's rms
// stress. Two cycles, because the short cycle after a reset at the peak of a slow mode is
// quiet too (a 60 mm plate stopped by one quiet cycle at 1e-6 moves again to 3e-5 of it).
// Also converged when the kinetic energy stays below the tolerance for 20,000 steps (after
// the static solve the round-off's net force on a body free in space accelerates it without a
// peak). Bodies that start moving (an impactor) are held in place during the static solve.
// Where the static solve does not converge it is still used when it lowered the largest
// free-node force (by the plain contact force) to 1e-2 of its start: it stalled at the kinks
// of contact pairs that opened (the mounted beam's clamps), and the relaxation removes the
// rest; otherwise it is dropped and the relaxation starts unrelaxed. What the relaxation
// cannot settle in `max_steps` (a slow mode excited by what the static solve left: the 1 m
// beam's first bending period is about 10 ms, 10^6 steps) ends at the step cap with a
// warning that gives the remaining amplitude.
// `static_solve` false: the dynamic relaxation alone (the tests compare the two). `watch`: a
// progress line for the static solve and the relaxation, and a stop request polled in both.
RelaxReport relax_prestress(World& world, const SceneSpec& spec, uint64_t max_steps = kRelaxMaxSteps,
                            double tolerance = kRelaxTolerance,
                            bool static_solve = true, const SetupWatch& watch = {});

// One line on the relaxation for the log and `shatter check`.
std::string relax_summary(const PrestressReport& report);

}  // namespace shatter
