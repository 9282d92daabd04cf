#pragma once
// Stable time step of the explicit central-difference scheme.
//
// For each triangle, the largest eigenvalue of M_e^-1 K_e (lumped element mass, small-strain
// stiffness) bounds the highest frequency of the assembled mesh from above (the assembled
// nodal masses are at least the element shares), so dt = 2/omega_max is a safe limit. With
// viscous damping sigma_v = k_s D the damping ratio of that mode is xi = c_max/(2 omega_max)
// (c_max the largest eigenvalue of M_e^-1 C_e) and the limit becomes
// dt = 2/omega (sqrt(1 + xi^2) - xi).
//
// Joints add stiffness: a joint's stiffness matrix in either direction has the row sum p
// (the fracture penalty; rows p/3, p/6, -p/3, -p/6 from the Simpson rule). Since the
// stiffness matrices add, lambda_max(M^-1 (K_e + K_j)) <= lambda_max(M^-1 K_e) +
// lambda_max(M^-1 K_j) (Weyl), and the joint part is bounded by Gershgorin's row sums
// (the sum of p over a node's joints, over its mass). Per triangle, omega^2 is its element
// bound plus the largest joint bound among its nodes.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/core/world.h"

namespace shatter {

struct DtEstimate {
  double dt = 0;                  // stable step, s
  uint32_t triangle = 0;          // the limiting triangle
  double omega = 0, xi = 0;       // its highest frequency (rad/s) and damping ratio
};

// Limit of one triangle with the given material parameters (reference geometry X, Y).
// The small-strain matrices of a linear triangle with corners X, Y, in the order (x0, y0, x1,
// y1, x2, y2): stiffness A B^T D B (D the plane elasticity of lambda, mu) and viscous damping
// A B^T V B (V = k_s diag(1, 1, 1/2)); A its area. triangle_dt takes their eigenvalues over the
// lumped mass; the assembled step (assembled_step.h) adds them into the mesh's matrices.
struct ElementMatrices {
  double area = 0;
  Eigen::Matrix<double, 6, 6> k, c;
};
ElementMatrices element_matrices(const double X[3], const double Y[3], double lambda, double mu, double k_s);

DtEstimate triangle_dt(const double X[3], const double Y[3], double density, double lambda,
                       double mu, double k_s, double extra_omega2 = 0.0);

// The same limit from the 3 x 3 strain-space form of the element matrices (the nonzero
// eigenvalues of B^T C B are those of C^1/2 B B^T C^1/2), solved in closed form: equal to
// triangle_dt to rounding (tests/timestep_test.cpp), and about an order of magnitude cheaper.
// The run's step check uses it on every sample step; the estimate that sets dt keeps
// triangle_dt, so dt is what it was.
DtEstimate triangle_dt_reduced(const double X[3], const double Y[3], double density, double lambda, double mu,
                               double k_s, double extra_omega2 = 0.0);

// A lower bound on that limit, from bounds on the largest eigenvalues of M^-1 K and M^-1 C by
// their traces and the traces of their squares (Wolkowicz-Styan): a few dozen operations,
// within a few per cent of the limit for well-shaped triangles (tests/timestep_test.cpp). The
// step check evaluates the limit only where this bound does not clear the step.
double triangle_dt_bound(const double X[3], const double Y[3], double density, double lambda, double mu, double k_s,
                         double extra_omega2 = 0.0);

DtEstimate estimate_stable_dt(const Model& model);

// The pieces of the estimate, for the mass scaling (engine/setup/mass_scaling.h): the joint and
// contact stiffness row sums per node, and one triangle's limit with them.
std::vector<double> stiffness_row_sums(const Model& model);
std::vector<double> contact_row_sums(const Model& model);  // the contact's part alone
double joint_row(const Model& model, uint32_t j);           // joint j's row sum (its larger penalty), Pa
DtEstimate triangle_limit(const Model& model, const std::vector<double>& rows, uint32_t t);
// That limit times the triangle's step gain (time.step_bound = "assembled"): what it may step
// at in the reference shape (estimate_stable_dt takes the least of them; subcycling's levels).
double stepping_limit(const Model& model, const std::vector<double>& rows, uint32_t t);
// Its two mass-dependent inputs: the joint and contact term (the largest row sum over node
// mass among the triangle's nodes, 1/s^2), and the limit for a given density and term.
double joint_term(const Model& model, const std::vector<double>& rows, uint32_t t);
DtEstimate triangle_limit_at(const Model& model, uint32_t t, double density, double extra);

// Density of a triangle's inertia: the material's, times its mass scale where it has one.
inline double inertial_density(const Model& model, uint32_t t) {
  const double rho = model.materials.density[model.triangles.material[t]];
  return model.triangles.mass_scale.empty() ? rho : rho * model.triangles.mass_scale[t];
}

// During the run the elements deform, and a stretched, thinned element has a shorter
// stable step than at the start (its smallest height shrinks). On sample steps the engine
// checks every alive triangle in its current shape: a cheap upper bound on omega^2 (the
// trace of M^-1 K, at least the largest eigenvalue) clears most of them; those it does not
// clear get the element eigenvalue bound of the current shape. Returns an empty string when
// dt is still stable, else a diagnosis naming the triangle.
// StepCheck holds the per-node joint and contact row sums (fixed by the model) and checks the
// triangles in parallel; the diagnosis names the triangle with the smallest current limit
// (the lowest id among equals, whatever the partition), or the first inverted one.
struct CurrentLimit {
  static constexpr uint32_t none = std::numeric_limits<uint32_t>::max();
  double dt = std::numeric_limits<double>::infinity();  // the smallest current limit found, s
  uint32_t triangle = none;                            // its triangle (none: all cleared)
  bool inverted = false;                               // `triangle` is inverted
};
class StepCheck {
 public:
  explicit StepCheck(const Model& model);
  // Diagnosis against Model::dt: empty when it is still stable.
  std::string operator()(const Model& model, const State& state) const;
  // The smallest current limit among the alive triangles whose limit is below `threshold`
  // (those whose cheap bound clears it are not evaluated), or the first inverted one.
  CurrentLimit limit(const Model& model, const State& state, double threshold) const;
  // The diagnosis of a limit found against the step `dt`: empty when dt is stable.
  std::string diagnose(const Model& model, const State& state, const CurrentLimit& l, double dt) const;

 private:
  std::vector<double> rows_;  // joint and contact stiffness row sums per node (empty: none)
};
std::string check_current_step(const Model& model, const State& state);  // StepCheck(model)(model, state)


}  // namespace shatter
