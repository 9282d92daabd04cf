// Elastic CST: patch test, objectivity, damping stress and nodal forces against closed forms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>

#include "engine/core/step.h"
#include "systems/gather/gather.h"
#include "systems/internal_force/elastic.h"
#include "systems/lanes/kernels.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

constexpr double kE = 70e9, kNu = 0.2, kRho = 2500;

// Oracle: St Venant-Kirchhoff Cauchy stress sigma = F S F^T / det F, S = C : E, written
// independently of the kernel with Eigen matrices.
Eigen::Matrix2d svk_cauchy(const Eigen::Matrix2d& F, bool plane_stress) {
  const double mu = kE / (2 * (1 + kNu));
  double lambda = kE * kNu / ((1 + kNu) * (1 - 2 * kNu));
  if (plane_stress) lambda = 2 * lambda * mu / (lambda + 2 * mu);
  const Eigen::Matrix2d E = 0.5 * (F.transpose() * F - Eigen::Matrix2d::Identity());
  const Eigen::Matrix2d S = lambda * E.trace() * Eigen::Matrix2d::Identity() + 2 * mu * E;
  return F * S * F.transpose() / F.determinant();
}

void deform(World& w, const Eigen::Matrix2d& F, const Eigen::Vector2d& c) {
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const Eigen::Vector2d X(w.model.nodes.x0[k], w.model.nodes.y0[k]);
    const Eigen::Vector2d x = F * X + c;
    w.state.nodes.x[k] = x(0);
    w.state.nodes.y[k] = x(1);
  }
}

void forces(World& w) {
  StepInfo info = StepInfo::fixed(w.model.dt, 0, true);
  elastic_force(w.model, w.state, info, 0, static_cast<uint32_t>(w.model.triangles.size()));
  gather_forces(w.model, w.state);
}

class PatchTest : public ::testing::TestWithParam<const char*> {};

}  // namespace

// A homogeneous deformation of an unstructured mesh gives the exact uniform stress in every
// element, and interior nodes carry no net force. Tolerance: the strain is ~3e-2, so the
// cancellation in F^T F - I costs about eps / 3e-2 ~ 1e-14 relative; 1e-12 leaves margin.
static void check_patch(World& w, bool ps) {
  Eigen::Matrix2d F;
  F << 1.03, 0.012, -0.008, 0.975;
  deform(w, F, Eigen::Vector2d(0.3, -0.1));
  forces(w);
  const Eigen::Matrix2d s = svk_cauchy(F, ps);
  const double scale = s.cwiseAbs().maxCoeff();
  double worst = 0;
  for (std::size_t t = 0; t < w.model.triangles.size(); ++t) {
    worst = std::max({worst, std::abs(w.state.triangles.sxx[t] - s(0, 0)), std::abs(w.state.triangles.syy[t] - s(1, 1)),
                      std::abs(w.state.triangles.sxy[t] - s(0, 1))});
  }
  EXPECT_LT(worst / scale, 1e-12);
  // Interior nodes: net force below 1e-9 of a typical element force (sigma * h).
  const double fscale = scale * 0.01;
  double worst_f = 0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const double X = w.model.nodes.x0[k], Y = w.model.nodes.y0[k];
    if (X < 1e-9 || X > 0.1 - 1e-9 || Y < 1e-9 || Y > 0.05 - 1e-9) continue;
    worst_f = std::max(worst_f, std::hypot(w.state.nodes.fx[k], w.state.nodes.fy[k]));
  }
  EXPECT_LT(worst_f / fscale, 1e-9);
}

TEST_P(PatchTest, HomogeneousDeformationGivesExactUniformStress) {
  World w = world_from(plate_scene(0.1, 0.05, 0.01, 1e-6, "", 0.0, GetParam()));
  check_patch(w, std::string(GetParam()) == "plane_stress");
}

// The same on a structured mesh given as tables (testing::grid_mesh, no Gmsh), 20 x 10 cells.
TEST_P(PatchTest, HomogeneousDeformationOnATableMeshWithoutGmsh) {
  World w = world_from_tables(plate_scene(0.1, 0.05, 0.01, 1e-6, "", 0.0, GetParam()),
                              {grid_mesh(0.0, 0.0, 0.1, 0.05, 20, 10)});
  ASSERT_EQ(w.model.triangles.size(), 400u);
  check_patch(w, std::string(GetParam()) == "plane_stress");
}

INSTANTIATE_TEST_SUITE_P(Idealisations, PatchTest, ::testing::Values("plane_stress", "plane_strain"));

// A 90 degree rigid rotation applied in 1000 small steps leaves the stress below 1e-9 E.
// (A small-strain law would give stresses of order E at 90 degrees: sym(R - I) = -I.)
TEST(Elastic, RigidRotationLeavesNoStress) {
  World w = world_from(plate_scene(0.05, 0.02, 0.005, 1e-6));
  double worst = 0;
  for (int i = 1; i <= 1000; ++i) {
    const double th = 0.5 * M_PI * i / 1000.0;
    Eigen::Matrix2d R;
    R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    deform(w, R, Eigen::Vector2d(0.01 * i, 0.0));
    forces(w);
    for (std::size_t t = 0; t < w.model.triangles.size(); ++t)
      worst = std::max({worst, std::abs(w.state.triangles.sxx[t]), std::abs(w.state.triangles.syy[t]),
                        std::abs(w.state.triangles.sxy[t])});
  }
  EXPECT_LT(worst, 1e-9 * kE);
}

// Viscous stress: a uniform velocity gradient L gives sigma_v = k_s sym(L) with
// k_s = 2 h beta sqrt(E rho) (physics.md section 1); a rigid spin gives none.
TEST(Elastic, ViscousStressEqualsClosedForm) {
  const double beta = 0.7;
  World w = world_from(plate_scene(0.05, 0.02, 0.005, 1e-6, "", beta));
  // The elastic part at rest is round-off (E eps ~ 1e-5 Pa): take it off so that the test
  // measures the viscous stress alone.
  forces(w);
  const std::vector<double> rxx = w.state.triangles.sxx, ryy = w.state.triangles.syy, rxy = w.state.triangles.sxy;
  Eigen::Matrix2d L;
  L << 3.0, 1.5, -0.5, -2.0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    const Eigen::Vector2d v = L * Eigen::Vector2d(w.model.nodes.x0[k], w.model.nodes.y0[k]);
    w.state.nodes.vx[k] = v(0);
    w.state.nodes.vy[k] = v(1);
  }
  forces(w);
  const Eigen::Matrix2d D = 0.5 * (L + L.transpose());
  double worst = 0;
  for (std::size_t t = 0; t < w.model.triangles.size(); ++t) {
    const double ks = 2 * w.model.triangles.h[t] * beta * std::sqrt(kE * kRho);
    worst = std::max({worst, std::abs(w.state.triangles.sxx[t] - rxx[t] - ks * D(0, 0)) / (ks * 3.0),
                      std::abs(w.state.triangles.syy[t] - ryy[t] - ks * D(1, 1)) / (ks * 3.0),
                      std::abs(w.state.triangles.sxy[t] - rxy[t] - ks * D(0, 1)) / (ks * 3.0)});
  }
  EXPECT_LT(worst, 1e-12);
  // Rigid spin: L antisymmetric, D = 0.
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) {
    w.state.nodes.vx[k] = -5.0 * w.model.nodes.y0[k];
    w.state.nodes.vy[k] = 5.0 * w.model.nodes.x0[k];
  }
  forces(w);
  double spin = 0;
  for (std::size_t t = 0; t < w.model.triangles.size(); ++t) {
    const double ks = 2 * w.model.triangles.h[t] * beta * std::sqrt(kE * kRho);
    spin = std::max({spin, std::abs(w.state.triangles.sxx[t] - rxx[t]) / (ks * 5.0),
                     std::abs(w.state.triangles.sxy[t] - rxy[t]) / (ks * 5.0)});
  }
  EXPECT_LT(spin, 1e-12);
}

// Nodal forces equal f_i = sigma n_i / 2, n_i the current outward normal of the edge
// opposite node i with the length of that edge (physics.md section 1).
TEST(Elastic, NodalForcesAreHalfStressTimesEdgeNormals) {
  World w = world_from(plate_scene(0.05, 0.02, 0.01, 1e-6));
  Eigen::Matrix2d F;
  F << 1.01, 0.02, 0.005, 0.99;
  deform(w, F, Eigen::Vector2d(0, 0));
  forces(w);
  const auto& T = w.model.triangles;
  double worst = 0, scale = 0;
  for (std::size_t t = 0; t < T.size(); ++t) {
    const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
    Eigen::Matrix2d s;
    s << w.state.triangles.sxx[t], w.state.triangles.sxy[t], w.state.triangles.sxy[t], w.state.triangles.syy[t];
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = n[(i + 1) % 3], b = n[(i + 2) % 3];
      const Eigen::Vector2d edge(w.state.nodes.x[b] - w.state.nodes.x[a], w.state.nodes.y[b] - w.state.nodes.y[a]);
      const Eigen::Vector2d normal(edge(1), -edge(0));  // outward for a counter-clockwise triangle
      const Eigen::Vector2d f = 0.5 * s * normal;
      const Eigen::Vector2d got(w.state.slots.fx[3 * t + i], w.state.slots.fy[3 * t + i]);
      worst = std::max(worst, (got - f).norm());
      scale = std::max(scale, f.norm());
    }
  }
  EXPECT_LT(worst / scale, 1e-12);
}

// The lane paths (2, 4 and 8 lanes, as far as the CPU has them) against the one-triangle
// path: the same forces and damping work bit for bit, on a plate (damped but for every
// seventh triangle) under a random deformation and random velocities, with some
// triangles torn (the one-triangle path), and again with a residual stress. Exact equality is
// the oracle: the lanes do the same operations in the same order.
TEST(Elastic, LanesGiveTheOneTriangleResultsBitwise) {
  World w = world_from(plate_scene(0.03, 0.01, 0.001, 1e-3, "", 1.0));
  const uint32_t nt = static_cast<uint32_t>(w.model.triangles.size());
  ASSERT_GT(nt, 300u);
  std::mt19937_64 rng(54321);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& S = w.state;
  for (std::size_t k = 0; k < S.nodes.x.size(); ++k) {
    S.nodes.x[k] += 1e-5 * u(rng);
    S.nodes.y[k] += 1e-5 * u(rng);
    S.nodes.vx[k] = u(rng);
    S.nodes.vy[k] = u(rng);
  }
  for (uint32_t t = 3; t < nt; t += 29) S.triangles.alive[t] = 0;
  // Undamped triangles (k_s = h beta' = 0) among the damped ones, as steel beside glass.
  for (uint32_t t = 1; t < nt; t += 7) w.model.triangles.h[t] = 0.0;
  for (double& d : S.triangles.damping_dissipated) d = 1e-3 * (1 + u(rng));
  StepInfo info = StepInfo::fixed(w.model.dt);
  for (bool prestress : {false, true}) {
    if (prestress) {
      w.model.triangles.s0xx.resize(nt);
      for (double& s : w.model.triangles.s0xx) s = 1e8 * u(rng);
    }
    State one = S;
    elastic_force(w.model, one, info, 0, nt, Lanes::one);
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
    };
    for (Lanes lanes : {Lanes::two, Lanes::four, Lanes::eight}) {
      const int width = lane_width(lanes);
      State many = S;
      elastic_force(w.model, many, info, 0, nt, lanes);
      const std::string what = "prestress " + std::to_string(prestress) + ", lanes " + std::to_string(width);
      EXPECT_TRUE(same(many.slots.fx, one.slots.fx)) << what;
      EXPECT_TRUE(same(many.slots.fy, one.slots.fy)) << what;
      EXPECT_TRUE(same(many.triangles.damping_dissipated, one.triangles.damping_dissipated)) << what;
    }
    // The forces are those of a deformed, moving plate (not all zero).
    double largest = 0;
    for (double f : one.slots.fx) largest = std::max(largest, std::abs(f));
    EXPECT_GT(largest, 1.0) << "prestress " << prestress;
  }
}
