// The viscous damping at the central velocity (time.viscous = "midpoint",
// systems/internal_force/viscous_midpoint.h): its 3 x 3 solve against the triangle's own 6 x 6
// system, the scheme's stability at the undamped limit for any damping (where the lagged form
// diverges), on a jointed, damped glass plate the run stable at the undamped limit and
// divergent 10 % above it, the energy balance, and the same bits in the lanes, one triangle at
// a time and on 1 and 2 threads.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <tbb/task_arena.h>

#include "engine/core/timestep.h"
#include "engine/io/checkpoint.h"
#include "engine/run/clock.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "engine/setup/continuation.h"
#include "engine/setup/builder.h"
#include "engine/setup/scene.h"
#include "systems/internal_force/viscous_midpoint.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

// Spectral radius of one step of central differences with the damping at the central velocity,
// v+ = v - dt M^-1 (K x + C (v + v+) / 2), x+ = x + dt v+ (x: x^n, v: v^{n-1/2}); `lagged`
// takes C v instead (the force phase's form).
double step_radius(const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, const Eigen::VectorXd& m, double dt,
                   bool lagged) {
  const Eigen::Index n = m.size();
  const Eigen::MatrixXd Mi = m.cwiseInverse().asDiagonal(), I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd L = lagged ? I : Eigen::MatrixXd(I + 0.5 * dt * Mi * C);
  const Eigen::MatrixXd R = lagged ? Eigen::MatrixXd(I - dt * Mi * C) : Eigen::MatrixXd(I - 0.5 * dt * Mi * C);
  Eigen::MatrixXd G(2 * n, 2 * n);
  G.bottomLeftCorner(n, n) = L.partialPivLu().solve(-dt * Mi * K);  // v+ from x
  G.bottomRightCorner(n, n) = L.partialPivLu().solve(R);            // v+ from v
  G.topLeftCorner(n, n) = I + dt * G.bottomLeftCorner(n, n);
  G.topRightCorner(n, n) = dt * G.bottomRightCorner(n, n);
  return G.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

// The 3 x 3 solve in strain-rate space is the triangle's own (M + h/2 C) v = M r with the
// element damping matrix of engine/core/timestep.h (A B^T V B, V = k_s diag(1, 1, 1/2), an
// independent assembly): on 200 random triangles (aspect ratios to about 20) and velocities,
// D(v) agrees to 1e-9 of |D(r)| (the 6 x 6 solve's rounding at damping ratios up to 1e4).
TEST(ViscousMidpoint, StrainRateIsTheTrianglesOwnImplicitSolve) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double X[3] = {0.0, 1e-3 * (1 + 0.5 * u(g)), 1e-3 * 0.5 * u(g)};
    const double Y[3] = {0.0, 1e-4 * u(g), 1e-3 * (0.05 + std::abs(u(g)))};
    if ((X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]) <= 0) continue;
    const double ks = 100.0 * std::pow(10.0, 2 * u(g)), m = 1e-3, h = 5e-9 * std::pow(10.0, 2 * u(g));
    Eigen::Matrix<double, 6, 1> r;
    for (int i = 0; i < 6; ++i) r(i) = u(g);
    const ElementMatrices e = element_matrices(X, Y, 1.0, 1.0, ks);
    const Eigen::Matrix<double, 6, 6> A = m * Eigen::Matrix<double, 6, 6>::Identity() + 0.5 * h * e.c;
    const Eigen::Matrix<double, 6, 1> v = A.partialPivLu().solve(m * r);
    // D of a velocity field: L = W Ds^-1.
    const double d00 = X[1] - X[0], d01 = X[2] - X[0], d10 = Y[1] - Y[0], d11 = Y[2] - Y[0];
    auto D = [&](const Eigen::Matrix<double, 6, 1>& q) {
      const double det = d00 * d11 - d01 * d10;
      const double j00 = d11 / det, j01 = -d01 / det, j10 = -d10 / det, j11 = d00 / det;
      const double w00 = q(2) - q(0), w01 = q(4) - q(0), w10 = q(3) - q(1), w11 = q(5) - q(1);
      return Eigen::Vector3d(w00 * j00 + w01 * j10, w10 * j01 + w11 * j11,
                             0.5 * ((w00 * j01 + w01 * j11) + (w10 * j00 + w11 * j10)));
    };
    const StrainRate s = midpoint_strain_rate(d00, d01, d10, d11, r(2) - r(0), r(4) - r(0), r(3) - r(1),
                                              r(5) - r(1), ks, 0.5 * h / m);
    const Eigen::Vector3d want = D(v);
    worst = std::max(worst, (Eigen::Vector3d(s.xx, s.yy, s.xy) - want).norm() / D(r).norm());
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("largest difference against the 6 x 6 solve: %.3g of |D(r)|\n", worst);
}

// Central differences with the damping at the central velocity are stable up to the undamped
// limit 2 / omega_max whatever the damping: on 300 random systems (2-6 degrees of freedom, K
// and C positive semi-definite, C of any rank and up to 30 times critical for the highest mode)
// one step's spectral radius at 0.999 of that limit is at most 1 (to 1e-7: a defective pair at
// radius 1 carries the square root of rounding). The lagged form at the same step exceeds 1 on
// those with damping (it needs 2 / omega (sqrt(1 + xi^2) - xi)).
TEST(ViscousMidpoint, SchemeIsStableAtTheUndampedLimitForAnyDamping) {
  std::mt19937_64 g(5);
  std::normal_distribution<double> z(0, 1);
  double worst = 0, lagged_least = INFINITY;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5, r = 1 + trial % n;
    Eigen::MatrixXd a(n, n), b(n, r);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = z(g);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < r; ++j) b(i, j) = z(g);
    const Eigen::MatrixXd K = a * a.transpose();
    Eigen::VectorXd m(n);
    for (int i = 0; i < n; ++i) m(i) = 0.5 + std::abs(z(g));
    const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
    const double w2 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.asDiagonal() * K * s.asDiagonal())
                          .eigenvalues()
                          .maxCoeff();
    const double scale = (trial % 4) * 10.0 * std::sqrt(w2);  // 0 to 30 times critical
    const Eigen::MatrixXd C = scale * b * b.transpose() / b.squaredNorm() * m.maxCoeff();
    const double dt = 0.999 * 2.0 / std::sqrt(w2);
    worst = std::max(worst, step_radius(K, C, m, dt, false));
    if (trial % 4) lagged_least = std::min(lagged_least, step_radius(K, C, m, dt, true));
  }
  EXPECT_LT(worst, 1 + 1e-7);
  EXPECT_GT(lagged_least, 1.0);
}

// On the jointed, damped plate the step of the midpoint form is the undamped limit of the
// assembled mesh: 2e4 steps at it (safety 1, every mode shaken in) do not gain energy, 1.1
// times it diverge, and the lagged form at the same step diverges too (its own limit is the
// damped one, measured 1.5 times shorter here).
TEST(ViscousMidpoint, JointedDampedPlateIsStableAtTheUndampedLimit) {
  const World lagged = world_from(jointed_damped_plate("assembled", "lagged"));
  World w = world_from(jointed_damped_plate("assembled", "midpoint"));
  // The undamped limit less the estimate's margin (1e-3, engine/core/assembled_step.cpp) and the
  // iterations' own spread over start vectors (3.4e-4 over ten): within 2e-3.
  EXPECT_NEAR(w.model.dt_stable, lagged.report.assembled.undamped, 2e-3 * w.model.dt_stable);
  EXPECT_GT(w.model.dt_stable, 1.2 * lagged.model.dt_stable);
  EXPECT_NE(viscous_summary(w).find("\"glass\""), std::string::npos) << viscous_summary(w);
  EXPECT_EQ(viscous_summary(lagged), "");
  std::printf("lagged %.4g s, midpoint %.4g s (the assembled mesh undamped %.4g s)\n", lagged.model.dt_stable,
              w.model.dt_stable, lagged.report.assembled.undamped);
  EXPECT_EQ(check_current_step(w.model, w.state), "");
  shake(w);
  EXPECT_LT(abs_energy_growth(w, 20000), 1.0 + 1e-9);
  World above = world_from(jointed_damped_plate("assembled", "midpoint"));
  shake(above);
  above.model.dt = 1.1 * above.model.dt_stable;  // bypasses the scene check on purpose
  EXPECT_GT(abs_energy_growth(above, 20000), 1e3);
  World old = world_from(jointed_damped_plate("assembled", "lagged"));
  shake(old);
  old.model.dt = w.model.dt_stable;
  EXPECT_GT(abs_energy_growth(old, 20000), 1e3);
}

// The energy balance holds with the midpoint form's damping work: the plate set moving in a
// smooth field (a bending wave and a shear, so that the step's own O(dt^2 omega^2) split of the
// energy is small, unlike a field with every mode in it), 5,000 steps at the element bounds'
// step: kinetic + strain + joint energy falls by the damping work to 1 % of that work
// (measured 0.63 %; the lagged form on the same plate at its own, 2.4 times shorter step,
// 0.23 %, printed beside it): a work not counted, or off by a constant factor, misses by more.
TEST(ViscousMidpoint, DampingWorkClosesTheEnergyBalance) {
  for (const char* form : {"midpoint", "lagged"}) {
    World w = world_from(jointed_damped_plate("element", form));
    const auto& N = w.model.nodes;
    for (std::size_t i = 0; i < N.size(); ++i) {
      w.state.nodes.vx[i] = 1e-3 * (N.y0[i] / 0.02 - 0.5);
      w.state.nodes.vy[i] = 1e-3 * std::sin(2 * M_PI * N.x0[i] / 0.04);
    }
    double e0 = -1, worst = 0, damped = 0, d0 = 0;
    advance(w, 5000, 1, 50, [&](const World& wd, double) {
      const auto& E = wd.state.energy;
      const double total = E.kinetic + E.strain + E.joint_stored + E.dissipated_damping;
      if (e0 < 0) e0 = total, d0 = E.dissipated_damping;
      worst = std::max(worst, std::abs(total - e0));
      damped = E.dissipated_damping - d0;
    });
    std::printf("%s: damping work %.4g of the energy, balance error %.3g of that work\n", form, damped / e0,
                worst / damped);
    if (std::string(form) == "midpoint") {
      EXPECT_GT(damped, 1e-4 * e0);
      EXPECT_LT(worst, 1e-2 * damped);
    }
  }
}

// The lane kernel and the one-triangle path give the same bits, and so do 1 and 2 threads:
// 500 steps of the shaken plate, every State column compared.
TEST(ViscousMidpoint, SameBitsInTheLanesOneAtATimeAndOnTwoThreads) {
  auto run = [](Lanes lanes, int threads) {
    World w = world_from(jointed_damped_plate("assembled", "midpoint"));
    shake(w);
    const Schedule schedule(w.model, static_cast<std::size_t>(threads), lanes);
    tbb::task_arena arena(threads);
    arena.execute([&] {
      for (uint64_t i = 0; i < 500; ++i) {
        const StepInfo info = StepInfo::fixed(w.model.dt, w.state.step, i % 50 == 0);
        schedule.step(w.model, w.state, info);
        w.state.step = info.n + 1;
      }
    });
    return w;
  };
  World widest = run(Lanes::widest, 1), one = run(Lanes::one, 1), two = run(Lanes::widest, 2);
  EXPECT_TRUE(differing_columns(widest.state, one.state).empty());
  EXPECT_TRUE(differing_columns(widest.state, two.state).empty());
  double work = 0;  // the midpoint system ran: it is the only damping of the plate
  for (const double d : widest.state.triangles.damping_dissipated) work += d;
  EXPECT_GT(work, 0.0);
}

// A run with the midpoint form stopped half-way and resumed (on another thread count) ends in the
// uninterrupted run's state, every column bitwise: the form keeps no state of its own. The plate
// pulled at one end, so that it deforms and its damping works.
TEST(ViscousMidpoint, ResumeIsBitwiseTheUninterruptedRun) {
  std::string s = jointed_damped_plate("element", "midpoint");
  s.replace(s.find("end = 1\n"), 8, "end = 4e-6\n");
  s += "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.02]\nfix = [\"x\", \"y\"]\n"
       "[[supports]]\nbody = \"plate\"\nmin = [0.04, 0.0]\nmax = [0.04, 0.02]\nvelocity = [1.0, 0.0]\n";
  World full = ran(s, 2, temp_path("midpoint_a.h5"));
  World second = resumed_at_half(s, 1, 2, "midpoint_b");
  EXPECT_TRUE(differing_columns(full.state, second.state).empty());
  EXPECT_GT(full.state.energy.dissipated_damping, 0.0);
}

// A material whose triangles share nodes (a plate without joints) keeps the lagged form, with a
// warning naming it, and its step is the lagged one; an unknown form is refused naming the key.
TEST(ViscousMidpoint, SharedNodesKeepTheLaggedFormAndAnUnknownFormNamesTheKey) {
  std::string s = plate_scene(0.04, 0.02, 0.003, 1.0, "", 1.0);
  std::string mid = s;
  mid.insert(mid.find("end = 1") + 8, "viscous = \"midpoint\"\n");
  const World a = world_from(s), b = world_from(mid);
  EXPECT_EQ(a.model.dt_stable, b.model.dt_stable);
  ASSERT_FALSE(b.report.warnings.empty());
  EXPECT_NE(b.report.warnings.back().find("\"glass\" keeps the lagged damping"), std::string::npos);
  const Schedule schedule(b.model);
  for (const System* sys : schedule.systems()) EXPECT_STRNE(sys->name, "viscous_midpoint");
  std::string bad = s;
  bad.insert(bad.find("end = 1") + 8, "viscous = \"implicit\"\n");
  try {
    world_from(bad);
    FAIL() << "an unknown damping form was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "time.viscous");
    EXPECT_GT(e.pos.line, 0);
  }
}
