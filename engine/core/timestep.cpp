#include "engine/core/timestep.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <spdlog/fmt/fmt.h>
#include <cmath>
#include <limits>
#include <vector>

namespace shatter {


namespace {

// Area and shape-function gradients of the linear triangle.
struct Gradients {
  double area, bx[3], by[3];
};
Gradients gradients(const double X[3], const double Y[3]) {
  const double a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  return {0.5 * a2,
          {(Y[1] - Y[2]) / a2, (Y[2] - Y[0]) / a2, (Y[0] - Y[1]) / a2},
          {(X[2] - X[1]) / a2, (X[0] - X[2]) / a2, (X[1] - X[0]) / a2}};
}

// The corners of triangle t in the positions x, y (current or reference).
void corners(const TriangleModel& T, uint32_t t, const std::vector<double>& x, const std::vector<double>& y, double X[3],
             double Y[3]) {
  const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
  for (int i = 0; i < 3; ++i) {
    X[i] = x[n[i]];
    Y[i] = y[n[i]];
  }
}

// G = B B^T in strain space (the rows of B: xx, yy, engineering xy) is made of these three sums.
struct Gram {
  double sxx, syy, sxy;
};
Gram gram(const Gradients& g) {
  Gram r{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    r.sxx += g.bx[i] * g.bx[i];
    r.syy += g.by[i] * g.by[i];
    r.sxy += g.bx[i] * g.by[i];
  }
  return r;
}

Eigen::Matrix3d elasticity(double lambda, double mu) {
  Eigen::Matrix3d C;
  C << lambda + 2 * mu, lambda, 0, lambda, lambda + 2 * mu, 0, 0, 0, mu;
  return C;
}

// The damped central-difference limit from the largest eigenvalues of M^-1 K (plus the joint
// and contact term) and of M^-1 C.
DtEstimate damped_limit(double k_max, double c_max, double extra_omega2) {
  DtEstimate e;
  e.omega = std::sqrt(k_max + extra_omega2);
  e.xi = c_max / (2.0 * e.omega);
  e.dt = 2.0 / e.omega * (std::sqrt(1.0 + e.xi * e.xi) - e.xi);
  return e;
}

// An upper bound on the largest eigenvalue of a 3 x 3 matrix with real eigenvalues from its
// trace and the trace of its square (Wolkowicz and Styan 1980: lambda_max <= m + s sqrt(n - 1),
// m the mean and s^2 the variance of the eigenvalues), and for non-negative ones never above
// the trace; raised by 1e-12 so that rounding cannot take it below the largest eigenvalue
// where the bound is attained (two equal smaller eigenvalues).
inline double largest_eigenvalue_bound(double tr, double tr2) {
  const double mean = tr / 3, var = std::max(0.0, tr2 / 3 - mean * mean);
  return std::min(tr, mean + std::sqrt(2 * var)) * (1 + 1e-12);
}

// The bound for G C, G = [[sxx, 0, sxy], [0, syy, sxy], [sxy, sxy, sxx + syy]] and the
// elasticity-like C = [[a, b, 0], [b, a, 0], [0, 0, d]].
inline double strain_space_bound(double sxx, double syy, double sxy, double a, double b, double d) {
  const double g[3][3] = {{sxx, 0, sxy}, {0, syy, sxy}, {sxy, sxy, sxx + syy}};
  const double C[3][3] = {{a, b, 0}, {b, a, 0}, {0, 0, d}};
  double P[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P[i][j] = g[i][0] * C[0][j] + g[i][1] * C[1][j] + g[i][2] * C[2][j];
  double tr2 = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) tr2 += P[i][j] * P[j][i];
  return largest_eigenvalue_bound(P[0][0] + P[1][1] + P[2][2], tr2);
}

}  // namespace

ElementMatrices element_matrices(const double X[3], const double Y[3], double lambda, double mu, double k_s) {
  const Gradients g = gradients(X, Y);
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    B(0, 2 * i) = g.bx[i];
    B(1, 2 * i + 1) = g.by[i];
    B(2, 2 * i) = g.by[i];
    B(2, 2 * i + 1) = g.bx[i];
  }
  const Eigen::Matrix3d C = elasticity(lambda, mu);
  Eigen::Matrix3d Cv;
  Cv << k_s, 0, 0, 0, k_s, 0, 0, 0, 0.5 * k_s;
  ElementMatrices e;
  e.area = g.area;
  e.k = g.area * B.transpose() * C * B;
  e.c = g.area * B.transpose() * Cv * B;
  return e;
}

DtEstimate triangle_dt(const double X[3], const double Y[3], double density, double lambda,
                       double mu, double k_s, double extra_omega2) {
  const ElementMatrices e = element_matrices(X, Y, lambda, mu, k_s);
  const double m = density * e.area / 3.0;
  const Eigen::Matrix<double, 6, 6> K = e.k / m, D = e.c / m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> ek(K, Eigen::EigenvaluesOnly);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> ed(D, Eigen::EigenvaluesOnly);
  return damped_limit(ek.eigenvalues().maxCoeff(), ed.eigenvalues().maxCoeff(), extra_omega2);
}

DtEstimate triangle_dt_reduced(const double X[3], const double Y[3], double density, double lambda, double mu,
                               double k_s, double extra_omega2) {
  const Gradients g = gradients(X, Y);
  const auto [sxx, syy, sxy] = gram(g);
  Eigen::Matrix3d G;
  G << sxx, 0, sxy, 0, syy, sxy, sxy, sxy, sxx + syy;
  // The nonzero eigenvalues of B^T C B are those of C^(1/2) G C^(1/2): with C = L L^T,
  // of L^T G L (3 x 3, symmetric positive semi-definite).
  const Eigen::Matrix3d L = elasticity(lambda, mu).llt().matrixL();
  const double area = g.area, m = density * area / 3.0;
  const Eigen::Matrix3d K = area / m * (L.transpose() * G * L);
  const Eigen::Vector3d cv(std::sqrt(k_s), std::sqrt(k_s), std::sqrt(0.5 * k_s));
  const Eigen::Matrix3d D = area / m * (cv.asDiagonal() * G * cv.asDiagonal());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ek, ed;
  ek.computeDirect(K, Eigen::EigenvaluesOnly);
  ed.computeDirect(D, Eigen::EigenvaluesOnly);
  return damped_limit(ek.eigenvalues().maxCoeff(), ed.eigenvalues().maxCoeff(), extra_omega2);
}

double triangle_dt_bound(const double X[3], const double Y[3], double density, double lambda, double mu, double k_s,
                         double extra_omega2) {
  const auto [sxx, syy, sxy] = gram(gradients(X, Y));
  const double per_mass = 3.0 / density;  // A / m, m = rho A / 3 per node
  const double w2 = per_mass * strain_space_bound(sxx, syy, sxy, lambda + 2 * mu, lambda, mu) + extra_omega2;
  const double c = per_mass * strain_space_bound(sxx, syy, sxy, k_s, 0.0, 0.5 * k_s);
  const double w = std::sqrt(w2), xi = c / (2 * w);
  return 2.0 / w * (std::sqrt(1 + xi * xi) - xi);
}

// Row sums of the stiffness that contact adds per node. A contact penalty p_n acting on a node
// that penetrates a target edge by d gives about 3 p_n d (the potential's slope 3/h over an edge
// of length h), twice for the two roles: 6 p_n per contact-capable node, with the largest
// penalty of the node's body.
std::vector<double> contact_row_sums(const Model& model) {
  std::vector<double> rows(model.nodes.size(), 0.0);
  const auto& C = model.contact;
  if (!C.any) return rows;
  std::vector<double> body_pn(model.bodies.size(), 0.0);
  for (std::size_t k = 0; k < C.body_a.size(); ++k)
    for (uint32_t b : {C.body_a[k], C.body_b[k]}) body_pn[b] = std::max(body_pn[b], C.normal_penalty[k]);
  const auto& T = model.triangles;
  std::vector<uint8_t> done(model.nodes.size(), 0);
  for (uint32_t t = 0; t < T.size(); ++t) {
    if (!C.capable[t]) continue;
    for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]})
      if (!done[n]) {
        rows[n] += 6.0 * body_pn[T.body[t]];
        done[n] = 1;
      }
  }
  return rows;
}

double joint_row(const Model& model, uint32_t j) {
  // Interface joints: stiffness per unit length K, so the row sum is K h0.
  const auto& I = model.interfaces;
  const uint32_t m = model.joints.material[j];
  return j < model.xn_begin ? model.joints.penalty[j] : std::max({I.k_n[m], I.k_t[m], I.k_c[m]}) * model.joints.h0[j];
}

// The contact's rows plus the joints': each joint adds its row sum to its four nodes.
std::vector<double> stiffness_row_sums(const Model& model) {
  std::vector<double> rows = contact_row_sums(model);
  for (uint32_t j = 0; j < model.joints.size(); ++j) {
    const double p = joint_row(model, j);
    for (uint32_t n : {model.joints.i0[j], model.joints.i1[j], model.joints.j0[j], model.joints.j1[j]}) rows[n] += p;
  }
  return rows;
}

StepCheck::StepCheck(const Model& model) {
  if (model.joints.size() || model.contact.any) rows_ = stiffness_row_sums(model);
}

namespace {
// 0: its current limit is at least `threshold`; 1: inverted; 2: its current stable step is
// below `threshold` (the element eigenvalue bound in `e`).
int check_triangle(const Model& model, const State& state, const std::vector<double>& rows, uint32_t t,
                   double threshold, DtEstimate& e) {
  const auto& T = model.triangles;
  // The element bound of the current shape times the triangle's step gain (patch_step.h).
  const double gain = T.step_gain.empty() ? 1.0 : T.step_gain[t];
  threshold /= gain;
  const auto& M = model.materials;
  double X[3], Y[3];
  corners(T, t, state.nodes.x, state.nodes.y, X, Y);
  const double a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  if (!(a2 > 0)) return 1;
  const uint32_t m = T.material[t];
  const double rhoA0 = inertial_density(model, t) * T.area0[t];
  const double ks = T.h[t] * M.viscous_lagged_per_h[m];  // the elastic law's own (prepare_elastic)
  const double extra = rows.empty() ? 0.0 : joint_term(model, rows, t);
  // First the trace bound, the cheapest (tr(M^-1 K) = 3 A (lambda + 3 mu) sum |grad N|^2 /
  // (rho A0), the same for C): it clears the triangles far above the threshold, most of a
  // graded mesh. Then the tighter bound by the trace of the square, then the limit itself.
  double g2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double ex = X[(i + 2) % 3] - X[(i + 1) % 3], ey = Y[(i + 2) % 3] - Y[(i + 1) % 3];
    g2 += (ex * ex + ey * ey) / (a2 * a2);
  }
  const double w2 = 1.5 * a2 * (M.lambda[m] + 3 * M.mu[m]) * g2 / rhoA0 + extra;
  const double c = 1.5 * a2 * 1.5 * ks * g2 / rhoA0;
  const double w = std::sqrt(w2), xi = c / (2 * w);
  if (2.0 / w * (std::sqrt(1 + xi * xi) - xi) >= threshold) return 0;
  // The element's mass: rho A0 / 3 per node, i.e. density rho A0 / A at the current area.
  const double density = rhoA0 / (0.5 * a2);
  if (triangle_dt_bound(X, Y, density, M.lambda[m], M.mu[m], ks, extra) >= threshold) return 0;
  // Not cleared by the bound: the element eigenvalue bound of the current shape.
  e = triangle_dt_reduced(X, Y, density, M.lambda[m], M.mu[m], ks, extra);
  e.triangle = t;
  const bool below = e.dt < threshold;
  e.dt *= gain;
  return below ? 2 : 0;
}

// The smaller of two limits, the lower id on a tie (so the reduction is order-free).
CurrentLimit smaller(const CurrentLimit& a, const CurrentLimit& b) {
  if (a.inverted != b.inverted) return a.inverted ? a : b;
  if (a.inverted) return a.triangle < b.triangle ? a : b;
  if (a.dt != b.dt) return a.dt < b.dt ? a : b;
  return a.triangle < b.triangle ? a : b;
}
}  // namespace

CurrentLimit StepCheck::limit(const Model& model, const State& state, double threshold) const {
  const auto& T = model.triangles;
  CurrentLimit none;
  return tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, static_cast<uint32_t>(T.size()), 1024), none,
      [&](const tbb::blocked_range<uint32_t>& r, CurrentLimit found) {
        DtEstimate e;
        const uint8_t* level = T.level.empty() ? nullptr : T.level.data();
        for (uint32_t t = r.begin(); t < r.end(); ++t) {
          if (!state.triangles.alive[t]) continue;
          // Subcycling: the triangle steps 2^level dt, so its limit counts over 2^level.
          const double steps = level ? std::ldexp(1.0, level[t]) : 1.0;
          const int k = check_triangle(model, state, rows_, t, threshold * steps, e);
          if (k == 1) return smaller(found, CurrentLimit{0, t, true});
          if (k == 2) found = smaller(found, CurrentLimit{e.dt / steps, t, false});
        }
        return found;
      },
      smaller);
}

std::string StepCheck::operator()(const Model& model, const State& state) const {
  return diagnose(model, state, limit(model, state, model.dt), model.dt);
}

std::string StepCheck::diagnose(const Model& model, const State& state, const CurrentLimit& l, double dt) const {
  const auto& T = model.triangles;
  if (l.triangle == CurrentLimit::none || (!l.inverted && l.dt >= dt)) return {};
  const uint32_t t = l.triangle;
  if (l.inverted)
    return "triangle " + std::to_string(t) + " of body \"" + model.bodies.name[T.body[t]] + "\" is inverted";
  const auto& x = state.nodes.x;
  const auto& y = state.nodes.y;
  const double area = 0.5 * ((x[T.n1[t]] - x[T.n0[t]]) * (y[T.n2[t]] - y[T.n0[t]]) -
                             (x[T.n2[t]] - x[T.n0[t]]) * (y[T.n1[t]] - y[T.n0[t]]));
  // Subcycling: a triangle at level k is checked at its own step 2^k dt against its own limit.
  const int k = T.level.empty() ? 0 : T.level[t];
  const std::string step = k ? fmt::format("the step {:.6g} s of subcycling level {} (time.subcycling)", std::ldexp(dt, k), k)
                             : fmt::format("the time step {:.6g} s", dt);
  return fmt::format(
      "{} exceeds the stable step {:.6g} s of triangle {} of body \"{}\" in its current shape (area ratio {:.3g}); "
      "large deformation shortened its stable step. Rerun with a smaller time.safety (for instance --set "
      "time.safety={:.3g}), {}",
      step, std::ldexp(l.dt, k), t, model.bodies.name[T.body[t]], area / T.area0[t], 0.5 * model.safety * l.dt / dt,
      k ? "or fewer levels" : "or with dt = \"auto\", which follows the shape");
}

std::string check_current_step(const Model& model, const State& state) { return StepCheck(model)(model, state); }

double joint_term(const Model& model, const std::vector<double>& rows, uint32_t t) {
  const auto& T = model.triangles;
  double extra = 0;
  for (uint32_t k : {T.n0[t], T.n1[t], T.n2[t]}) extra = std::max(extra, rows[k] * model.nodes.inv_mass[k]);
  return extra;
}

DtEstimate triangle_limit_at(const Model& model, uint32_t t, double density, double extra) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  double X[3], Y[3];
  corners(T, t, model.nodes.x0, model.nodes.y0, X, Y);
  const uint32_t m = T.material[t];
  // The damping is the material's (k_s from its own density); a mass scale adds inertia only.
  const double ks = T.h[t] * M.viscous_lagged_per_h[m];
  DtEstimate e = triangle_dt(X, Y, density, M.lambda[m], M.mu[m], ks, extra);
  e.triangle = t;
  return e;
}

DtEstimate triangle_limit(const Model& model, const std::vector<double>& rows, uint32_t t) {
  return triangle_limit_at(model, t, inertial_density(model, t), joint_term(model, rows, t));
}

double stepping_limit(const Model& model, const std::vector<double>& rows, uint32_t t) {
  const double dt = triangle_limit(model, rows, t).dt;
  return model.triangles.step_gain.empty() ? dt : dt * model.triangles.step_gain[t];
}

DtEstimate estimate_stable_dt(const Model& model) {
  const std::vector<double> rows = stiffness_row_sums(model);
  DtEstimate best;
  best.dt = std::numeric_limits<double>::infinity();
  for (uint32_t t = 0; t < model.triangles.size(); ++t) {
    DtEstimate e = triangle_limit(model, rows, t);
    if (!model.triangles.step_gain.empty()) e.dt *= model.triangles.step_gain[t];
    if (e.dt < best.dt) best = e;
  }
  return best;
}

}  // namespace shatter
