#include "engine/timestep.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

namespace shatter {

double viscous_coefficient(double h, double beta, double young, double density) {
  return 2.0 * h * beta * std::sqrt(young * density);
}

DtEstimate triangle_dt(const double X[3], const double Y[3], double density, double lambda,
                       double mu, double k_s, double extra_omega2) {
  // Shape function gradients of the linear triangle.
  const double a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  const double area = 0.5 * a2;
  const double bx[3] = {(Y[1] - Y[2]) / a2, (Y[2] - Y[0]) / a2, (Y[0] - Y[1]) / a2};
  const double by[3] = {(X[2] - X[1]) / a2, (X[0] - X[2]) / a2, (X[1] - X[0]) / a2};
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    B(0, 2 * i) = bx[i];
    B(1, 2 * i + 1) = by[i];
    B(2, 2 * i) = by[i];
    B(2, 2 * i + 1) = bx[i];
  }
  Eigen::Matrix3d C;
  C << lambda + 2 * mu, lambda, 0, lambda, lambda + 2 * mu, 0, 0, 0, mu;
  Eigen::Matrix3d Cv;
  Cv << k_s, 0, 0, 0, k_s, 0, 0, 0, 0.5 * k_s;
  const double m = density * area / 3.0;
  const Eigen::Matrix<double, 6, 6> K = area * B.transpose() * C * B / m;
  const Eigen::Matrix<double, 6, 6> D = area * B.transpose() * Cv * B / m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> ek(K, Eigen::EigenvaluesOnly);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> ed(D, Eigen::EigenvaluesOnly);
  DtEstimate e;
  e.omega = std::sqrt(ek.eigenvalues().maxCoeff() + extra_omega2);
  const double c = ed.eigenvalues().maxCoeff();
  e.xi = c / (2.0 * e.omega);
  e.dt = 2.0 / e.omega * (std::sqrt(1.0 + e.xi * e.xi) - e.xi);
  return e;
}

DtEstimate estimate_stable_dt(const Model& model) {
  const auto& T = model.triangles;
  const auto& M = model.materials;
  std::vector<double> joint_rows(model.nodes.size(), 0.0);
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const double p = model.crack.penalty[model.joints.material[j]];
    for (uint32_t n : {model.joints.i0[j], model.joints.i1[j], model.joints.j0[j], model.joints.j1[j]}) joint_rows[n] += p;
  }
  DtEstimate best;
  best.dt = std::numeric_limits<double>::infinity();
  for (uint32_t t = 0; t < T.size(); ++t) {
    const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
    double X[3], Y[3];
    for (int i = 0; i < 3; ++i) {
      X[i] = model.nodes.x0[n[i]];
      Y[i] = model.nodes.y0[n[i]];
    }
    const uint32_t m = T.material[t];
    const double ks = viscous_coefficient(T.h[t], M.damping[m], M.young[m], M.density[m]);
    double extra = 0;
    for (int i = 0; i < 3; ++i) extra = std::max(extra, joint_rows[n[i]] * model.nodes.inv_mass[n[i]]);
    DtEstimate e = triangle_dt(X, Y, M.density[m], M.lambda[m], M.mu[m], ks, extra);
    if (e.dt < best.dt) {
      best = e;
      best.triangle = t;
    }
  }
  return best;
}

}  // namespace shatter
