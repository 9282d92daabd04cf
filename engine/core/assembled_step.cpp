#include "engine/core/assembled_step.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <cmath>
#include <random>

#include "engine/core/timestep.h"

namespace shatter {

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Triplets = std::vector<Eigen::Triplet<double>>;

// Element stiffness and damping (small strain, reference shape) of triangle t, added to K and C.
void add_element(const Model& model, uint32_t t, Triplets& K, Triplets& C) {
  const auto& T = model.triangles;
  const auto& N = model.nodes;
  const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
  double X[3], Y[3];
  for (int i = 0; i < 3; ++i) X[i] = N.x0[n[i]], Y[i] = N.y0[n[i]];
  const auto& M = model.materials;
  const uint32_t m = T.material[t];
  const double ks = T.h[t] * M.viscous_lagged_per_h[m];
  const ElementMatrices e = element_matrices(X, Y, M.lambda[m], M.mu[m], ks);
  const auto& k = e.k;
  const auto& c = e.c;
  for (int r = 0; r < 6; ++r)
    for (int q = 0; q < 6; ++q) {
      const int gr = 2 * static_cast<int>(n[r / 2]) + r % 2, gq = 2 * static_cast<int>(n[q / 2]) + q % 2;
      K.emplace_back(gr, gq, k(r, q));
      if (ks > 0) C.emplace_back(gr, gq, c(r, q));
    }
}

// Joint j: the relative displacement of its sides by the Simpson rule, rows p/3, p/6, -p/3,
// -p/6 in each direction (p its larger penalty, joint_row).
void add_joint(const Model& model, uint32_t j, Triplets& K) {
  const auto& J = model.joints;
  const uint32_t q[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
  const double p = joint_row(model, j);
  const double S[2][2] = {{1.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 3}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int d = 0; d < 2; ++d)
        K.emplace_back(2 * q[r] + d, 2 * q[c] + d, ((r < 2) == (c < 2) ? p : -p) * S[r % 2][c % 2]);
}

// The mass-normalised K and C of the whole model.
void assemble(const Model& model, Sparse& A, Sparse& C) {
  const int n = 2 * static_cast<int>(model.nodes.size());
  Triplets k, c;
  // The elastic and Mooney-Rivlin triangles: the range of a rigid model (from mr_end on, refused
  // by the loader today) would carry no internal force.
  for (uint32_t t = 0; t < model.mr_end; ++t) add_element(model, t, k, c);
  for (uint32_t j = 0; j < model.joints.size(); ++j) add_joint(model, j, k);
  const std::vector<double> rows = contact_row_sums(model);
  for (int i = 0; i < n; ++i)
    if (rows[i / 2] > 0) k.emplace_back(i, i, rows[i / 2]);
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s(i) = std::sqrt(model.nodes.inv_mass[i / 2]);
  A.resize(n, n);
  C.resize(n, n);
  A.setFromTriplets(k.begin(), k.end());
  C.setFromTriplets(c.begin(), c.end());
  A = s.asDiagonal() * A * s.asDiagonal();
  C = s.asDiagonal() * C * s.asDiagonal();
}

// y = a A x + c C x, row by row in parallel: each row's sum in its own order, so the same bits
// on any thread count.
void apply(const Sparse& A, const Sparse& C, double a, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, A.outerSize(), 256), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i < r.end(); ++i) {
      double sa = 0, sc = 0;
      for (Sparse::InnerIterator it(A, i); it; ++it) sa += it.value() * x(it.index());
      for (Sparse::InnerIterator it(C, i); it; ++it) sc += it.value() * x(it.index());
      y(i) = a * sa + c * sc;
    }
  });
}

// `its` power iterations on G = a A + c C from x (normalised in place); returns the Rayleigh
// quotient and its relative change over the last tenth of the iterations.
double power(const Sparse& A, const Sparse& C, double a, double c, int its, Eigen::VectorXd& x, double& change) {
  double r = 0, r_mark = 0;
  Eigen::VectorXd y(x.size());
  for (int i = 0; i < its; ++i) {
    apply(A, C, a, c, x, y);
    r = x.dot(y);
    x = y / y.norm();
    if (i == its - 1 - its / 10) r_mark = r;
  }
  change = r > 0 ? std::abs(r - r_mark) / r : 0.0;
  return r;
}

}  // namespace

// The step's relative margin for the part of the iteration's error its last change does not
// show. On the midpoint test's jointed plate (tests/viscous_midpoint_test.cpp, where the step is
// the undamped limit), without this margin, six start vectors (the generator's seeds 1-5 and
// this one) ended between 4.8e-5 below and 3.1e-4 above the step that 20,000 iterations give, and
// two of them gave a step at which the plate diverged; with 1e-3 ten (seeds 1-9 and this) hold.
constexpr double kUnseen = 1e-3;

AssembledLimit assembled_limit(const Model& model) {
  Sparse A, C;
  assemble(model, A, C);
  AssembledLimit out;
  std::mt19937_64 gen(20261222);
  Eigen::VectorXd x(A.rows());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = static_cast<double>(gen() >> 11) * 0x1.0p-53 - 0.5;
  x /= x.norm();
  double change = 0;
  const double la = power(A, C, 1.0, 0.0, 600, x, change);
  out.undamped = 2.0 / std::sqrt(la);
  out.iterations = 600;
  double dt = out.undamped;
  for (int outer = 0; outer < 8; ++outer) {
    // The vector's own quadratic: dt^2/4 x^T A x + dt/2 x^T C x = 1.
    Eigen::VectorXd y(x.size());
    apply(A, C, 1.0, 0.0, x, y);
    const double a = x.dot(y);
    apply(A, C, 0.0, 1.0, x, y);
    const double c = x.dot(y);
    const double next = 2.0 * (std::sqrt(0.25 * c * c + a) - 0.5 * c) / a;
    const bool done = std::abs(next - dt) <= 1e-6 * dt;
    dt = next;
    power(A, C, 0.25 * dt * dt, 0.5 * dt, 200, x, change);
    out.iterations += 200;
    if (done) break;
  }
  const double g = power(A, C, 0.25 * dt * dt, 0.5 * dt, 400, x, change);
  out.iterations += 400;
  out.uncertainty = change;
  // At dt the eigenvalue is g (from below); at dt / g it is at most 1 (both terms shrink at least
  // in proportion), then the margin for what the iteration has not yet found: ten times its last
  // change, and kUnseen for what the change does not show.
  out.dt = dt / std::max(g, 1.0) / (1.0 + 10.0 * change + kUnseen);
  return out;
}

}  // namespace shatter
