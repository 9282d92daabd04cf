// Residual stress of tempered glass (engine/setup/prestress.h): the field, equilibrium at rest,
// and the fragmentation its stored energy drives.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "engine/setup/prestress.h"
#include "systems/fracture_update/fracture_update.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::advance;
using testing::world_from;

// An 8 mm ply of glass whose own strength is 45 MPa, with a residual stress field.
// 0.1 ms of a cracking glass (45 MPa, G = 10 J/m^2, damping 0.1): the head of every scene here.
std::string cracking_glass() {
  return "[time]\nend = 1e-4\n" + testing::glass_material("glass", 0.1) +
         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n";
}

std::string ply_scene(double mid_tension, const std::string& shape, double mesh, const std::string& extra = "") {
  std::string s = cracking_glass() +
                  fmt::format("[[bodies]]\nname = \"ply\"\nmaterial = \"glass\"\nmesh_size = {}\nshape = {}\n", mesh, shape);
  if (mid_tension > 0) s += fmt::format("residual_stress = {{ mid_plane_tension = {} }}\n", mid_tension);
  return s + extra;
}

const char* kStrip = "{ type = \"rectangle\", min = [0.0, 0.0], max = [0.06, 0.008] }";

TEST(Prestress, ParabolaMeanIsTheExactMeanOverATriangle) {
  // Against a 7-point rule (exact for quadratics) on a skew triangle.
  const double z[3] = {-0.9, 0.35, 0.7};
  // Barycentric points: centroid, edge midpoints, vertices (Simpson-like rule, exact to degree 2).
  double sum = 0;
  const double lv[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double lm[3][3] = {{0.5, 0.5, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}};
  auto f = [&](const double* l) {
    const double zz = l[0] * z[0] + l[1] * z[1] + l[2] * z[2];
    return 1 - 3 * zz * zz;
  };
  const double lc[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  sum += 27.0 / 60 * f(lc);
  for (auto& l : lv) sum += 3.0 / 60 * f(l);
  for (auto& l : lm) sum += 8.0 / 60 * f(l);
  EXPECT_NEAR(parabola_mean(z[0], z[1], z[2]), sum, 1e-14);
}

TEST(Prestress, FieldIsSelfEquilibrated) {
  // The continuous field over the section (Gauss-Legendre, exact for the quadratic and the
  // cubic moment integrand): net force and moment vanish.
  const double sm = 40e6, t = 0.008;
  const double g[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, wg[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double force = 0, moment = 0;
  for (int i = 0; i < 3; ++i) {
    const double s = sm * (1 - 3 * g[i] * g[i]), z = g[i] * t / 2;
    force += wg[i] * s * t / 2;
    moment += wg[i] * s * z * t / 2;
  }
  EXPECT_LT(std::abs(force), 1e-6 * sm * t);
  EXPECT_LT(std::abs(moment), 1e-6 * sm * t * t);
  // The discrete field the elements carry: the exact means, so the net force over the ply
  // (sum of S0 A over the strip / its length) vanishes to round-off.
  World w = world_from(ply_scene(sm, kStrip, 0.001));
  double f = 0, m = 0;
  const auto& T = w.model.triangles;
  for (std::size_t k = 0; k < T.size(); ++k) {
    const double yc = (w.model.nodes.y0[T.n0[k]] + w.model.nodes.y0[T.n1[k]] + w.model.nodes.y0[T.n2[k]]) / 3;
    f += T.s0xx[k] * T.area0[k] / 0.06;
    m += T.s0xx[k] * T.area0[k] * (yc - t / 2) / 0.06;
  }
  std::printf("discrete net force %.3g N/m, moment %.3g N (bound 1e-6 sigma_m t = %.3g)\n", f, m, 1e-6 * sm * t);
  EXPECT_LT(std::abs(f), 1e-6 * sm * t);
  // The centroid-weighted moment is a quadrature of the exact one, its error O(h^2) of the
  // field's moment scale sigma_m t^2 / 10 (here h / t = 1/8): a percent bound.
  EXPECT_LT(std::abs(m), 1e-2 * sm * t * t);
}

TEST(Prestress, PlateAtRestStaysAtRest) {
  const SceneSpec spec = load_scene_text(ply_scene(40e6, kStrip, 0.001), "test.toml");
  World w = build_world(spec);
  ASSERT_FALSE(w.model.triangles.s0xx.empty());
  // Field energy scale: sum A S0^2 / (2 E).
  double field = 0;
  for (std::size_t k = 0; k < w.model.triangles.size(); ++k)
    field += 0.5 * w.model.triangles.area0[k] * w.model.triangles.s0xx[k] * w.model.triangles.s0xx[k] / 70e9;
  EXPECT_GT(w.state.energy0, 0.1 * field);  // the relaxed field keeps its stored energy
  double ke_max = 0;
  advance(w, 10000, 2, 100, [&](const World& ww, double) { ke_max = std::max(ke_max, ww.state.energy.kinetic); });
  std::printf("field energy %.4g J/m, stored at t = 0 %.4g J/m, largest kinetic energy over 1e4 steps %.3g J/m (%s)\n",
              field, w.state.energy0, ke_max, relax_summary(w.report.relax).c_str());
  // Bound: 1e-9 of the field's energy, the relaxation's own tolerance. The static solve leaves
  // round-off (measured 5e-12 of it; the dynamic relaxation alone left 5e-8).
  EXPECT_TRUE(w.report.relax.newton_converged);
  EXPECT_LT(ke_max, 1e-9 * field);
  EXPECT_EQ(w.state.events.broken, 0u);
  // The plate converges (no slow mode is excited), and the report's stress amplitudes obey
  // K / U = (residual / field)^2 with the same modulus and area (round-off bound).
  EXPECT_TRUE(w.report.relax.converged);
  const double ratio = w.report.relax.residual_stress / w.report.relax.field_stress;
  EXPECT_NEAR(ratio * ratio, w.report.relax.last_peak / field, 1e-9 * w.report.relax.last_peak / field);
  EXPECT_LT(ratio, std::sqrt(1e-9) * (1 + 1e-12));
}

// The Coulomb term at rest: slanted joints under a tempered face's compression carry a shear
// traction |sxx| nx ux, up to about half the face's 80 MPa. With a shear strength of 25 MPa the
// field is refused, naming the key; with shear_friction 0.9 the joints hold it on their
// pressed law (f_s + mu |sigma|, held there by prestress.cpp as crack_one takes it), and the
// plate relaxes to rest with no joint damaged (the bounds of PlateAtRestStaysAtRest).
TEST(Prestress, TheCoulombTermHoldsTheTemperedFacesShearAtRest) {
  auto text = [](double mu) {
    std::string s = "[time]\nend = 1e-4\n" + testing::glass_material("glass", 0.1) +
                    fmt::format("[materials.glass.fracture]\ntensile_strength = 45e6\nshear_strength = 25e6\n"
                                "fracture_energy = 10.0\nshear_friction = {}\n", mu);
    return s + fmt::format("[[bodies]]\nname = \"ply\"\nmaterial = \"glass\"\nmesh_size = 0.001\nshape = {}\n"
                           "residual_stress = {{ mid_plane_tension = 40e6 }}\n", kStrip);
  };
  try {
    build_world(load_scene_text(text(0.0), "test.toml"));
    ADD_FAILURE() << "without the Coulomb term the field should be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bodies[0].residual_stress"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceeds the strength"), std::string::npos) << e.what();
  }
  World w = build_world(load_scene_text(text(0.9), "test.toml"));
  double field = 0;
  for (std::size_t k = 0; k < w.model.triangles.size(); ++k)
    field += 0.5 * w.model.triangles.area0[k] * w.model.triangles.s0xx[k] * w.model.triangles.s0xx[k] / 70e9;
  double ke_max = 0;
  advance(w, 10000, 2, 100, [&](const World& ww, double) { ke_max = std::max(ke_max, ww.state.energy.kinetic); });
  std::printf("mu 0.9: largest kinetic energy over 1e4 steps %.3g J/m against the field's %.4g J/m (%s)\n", ke_max,
              field, relax_summary(w.report.relax).c_str());
  EXPECT_LT(ke_max, 1e-9 * field);
  EXPECT_EQ(w.state.events.broken, 0u);
  double dmax = 0;
  for (const auto* col : {&w.state.joints.dmax0, &w.state.joints.dmax1, &w.state.joints.dmax2})
    for (double d : *col) dmax = std::max(dmax, d);
  EXPECT_EQ(dmax, 0.0) << "a joint was damaged at rest";
}

// A laminate prestressed on one side (a tempered ply over an annealed one, a PVB interlayer
// bonded to both by Xu-Needleman joints, free in space): the ply's free-edge zones shear the
// interlayer and bend the laminate a little; relaxed, nothing moves at t = 0 and no joint is
// damaged.
TEST(Prestress, LaminatePrestressedOnOneSideStaysAtRest) {
  const std::string scene =
      cracking_glass() +
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nidealisation = \"plane_strain\"\n"
      "[[bodies]]\nname = \"bottom\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.08, 0.008] }\n"
      "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.001\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.008], max = [0.08, 0.00952] }\n"
      "[[bodies]]\nname = \"top\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.00952], max = [0.08, 0.01752] }\n"
      "residual_stress = { mid_plane_tension = 40e6 }\n"
      "[[interfaces]]\nbetween = [\"bottom\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n"
      "[[interfaces]]\nbetween = [\"pvb\", \"top\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n";
  World w = world_from(scene);
  const Model& M = w.model;
  ASSERT_GT(M.xn_end, M.xn_begin);
  double field = 0;
  for (std::size_t k = 0; k < M.triangles.size(); ++k)
    field += 0.5 * M.triangles.area0[k] * M.triangles.s0xx[k] * M.triangles.s0xx[k] / 70e9;
  // The bonds' stored energy at t = 0 (the sample evaluation at the relaxed state).
  double bonds = 0;
  for (uint32_t j = M.xn_begin; j < M.xn_end; ++j) bonds += w.state.joints.stored[j];
  double ke_max = 0;
  advance(w, 10000, 2, 100, [&](const World& ww, double) { ke_max = std::max(ke_max, ww.state.energy.kinetic); });
  std::printf("field energy %.4g J/m; %s; bond energy at t = 0 %.3g J/m; largest kinetic energy over 1e4 steps %.3g J/m\n",
              field, relax_summary(w.report.relax).c_str(), bonds, ke_max);
  EXPECT_TRUE(w.report.relax.converged);
  // The same bound as for the plate: 1e-9 of the field's energy (measured 2e-14 of it after
  // the static solve; the dynamic relaxation alone, which the laminate's slow bending held
  // back, left 1.4e-10 after 15,766 steps).
  EXPECT_TRUE(w.report.relax.newton_converged);
  EXPECT_LT(ke_max, 1e-9 * field);
  EXPECT_EQ(w.state.events.broken, 0u);
}

// A tempered ply clamped at both ends between rubber strips (their outer faces held) that
// touch it at zero overlap, as the beam's plies sit in their clamps: the free-edge zones of the
// field move the ply's faces in the clamps by microns, opening contact here and closing it
// there. The static solve holds the touching pairs by ties and releases those in tension; it
// is used, and the relaxation after it converges by its own test. Without the ties it could
// not be used (a step that opens a pair leaves the next Jacobian without its stiffness).
TEST(Prestress, PlyClampedBetweenRubberStripsStaysAtRest) {
  std::string clamps;
  for (const auto& [x0, x1] : {std::pair{0.0, 0.01}, std::pair{0.05, 0.06}}) {
    for (const auto& [y0, y1, held] : {std::tuple{-0.003, 0.0, -0.003}, std::tuple{0.008, 0.011, 0.011}}) {
      const std::string name = fmt::format("rubber_{}_{}", x0 > 0 ? "right" : "left", y0 < 0 ? "low" : "high");
      clamps += fmt::format("[[bodies]]\nname = \"{0}\"\nmaterial = \"rubber\"\nmesh_size = 0.0015\n"
                            "shape = {{ type = \"rectangle\", min = [{1}, {2}], max = [{3}, {4}] }}\n"
                            "[[supports]]\nbody = \"{0}\"\nmin = [{1}, {5}]\nmax = [{3}, {5}]\nfix = [\"x\", \"y\"]\n",
                            name, x0, y0, x1, y1, held);
    }
  }
  const std::string rubber =
      "[materials.rubber]\nmodel = \"mooney_rivlin\"\ndensity = 1000.0\nmu1 = 7.9310345e5\nmu2 = 0.0\nk1 = 7.6666667e6\n"
      "idealisation = \"plane_stress\"\ndamping = 0.1\n";
  const std::string pairs =
      "[contact]\npairs = [{ between = [\"ply\", \"rubber_left_low\"], friction = 0.5 }, "
      "{ between = [\"ply\", \"rubber_left_high\"], friction = 0.5 }, "
      "{ between = [\"ply\", \"rubber_right_low\"], friction = 0.5 }, "
      "{ between = [\"ply\", \"rubber_right_high\"], friction = 0.5 }]\n";
  World w = world_from(ply_scene(40e6, kStrip, 0.002, rubber + clamps + pairs));
  const Model& M = w.model;
  double field = 0;
  for (std::size_t k = 0; k < M.triangles.size(); ++k)
    field += 0.5 * M.triangles.area0[k] * M.triangles.s0xx[k] * M.triangles.s0xx[k] / 70e9;
  double ke_max = 0;
  advance(w, 10000, 2, 100, [&](const World& ww, double) { ke_max = std::max(ke_max, ww.state.energy.kinetic); });
  std::printf("field energy %.4g J/m; %s; largest kinetic energy over 1e4 steps %.3g J/m\n", field,
              relax_summary(w.report.relax).c_str(), ke_max);
  EXPECT_GT(w.report.relax.newton_ties, 0u);
  EXPECT_TRUE(w.report.relax.newton_used);
  EXPECT_TRUE(w.report.relax.converged);
  EXPECT_LT(ke_max, 1e-9 * field);
  EXPECT_EQ(w.state.events.broken, 0u);
}

// The two ways to the equilibrium: a laminate like the one above (40 mm, 2 mm mesh), relaxed
// again from its unrelaxed shape by the dynamic relaxation alone, closes in on where the
// static solve put it.
TEST(Prestress, DynamicRelaxationClosesInOnTheStaticSolve) {
  const SceneSpec spec = load_scene_text(
      cracking_glass() +
          "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nidealisation = \"plane_strain\"\n"
          "[[bodies]]\nname = \"bottom\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
          "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.04, 0.008] }\n"
          "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.002\n"
          "shape = { type = \"rectangle\", min = [0.0, 0.008], max = [0.04, 0.00952] }\n"
          "[[bodies]]\nname = \"top\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
          "shape = { type = \"rectangle\", min = [0.0, 0.00952], max = [0.04, 0.01752] }\n"
          "residual_stress = { mid_plane_tension = 40e6 }\n"
          "[[interfaces]]\nbetween = [\"bottom\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n"
          "[[interfaces]]\nbetween = [\"pvb\", \"top\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\ng2c = 450.0\n",
      "test.toml");
  World w = build_world(spec);
  std::printf("%s\n", relax_summary(w.report.relax).c_str());
  ASSERT_TRUE(w.report.relax.newton_converged);  // the static solve is what was used
  const std::vector<double> xs = w.state.nodes.x, ys = w.state.nodes.y;
  const std::size_t n = xs.size();
  double moved = 0;
  for (std::size_t k = 0; k < n; ++k)
    moved = std::max(moved, std::hypot(xs[k] - w.model.nodes.x0[k], ys[k] - w.model.nodes.y0[k]));
  // The dynamic relaxation alone from the unrelaxed shape, stopped at 1,000 steps, by its own
  // test (1e-9), and run to 200,000 steps (tolerance 1e-13): its distance to the static result, largest
  // over the nodes. The laminate is free in space, so the two may differ by a rigid motion
  // (the relaxation's round-off drift): the dynamic result is first fitted onto the static one
  // (2D Procrustes: centroids, then the rotation).
  auto distance_after = [&](uint64_t max_steps, double tolerance) {
    w.state.nodes.x = w.model.nodes.x0;
    w.state.nodes.y = w.model.nodes.y0;
    const RelaxReport dyn = relax_prestress(w, spec, max_steps, tolerance, false);
    const auto& xd = w.state.nodes.x;
    const auto& yd = w.state.nodes.y;
    double cxs = 0, cys = 0, cxd = 0, cyd = 0;
    for (std::size_t k = 0; k < n; ++k) {
      cxs += xs[k] / n, cys += ys[k] / n, cxd += xd[k] / n, cyd += yd[k] / n;
    }
    double cross = 0, dot = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double ax = xd[k] - cxd, ay = yd[k] - cyd, bx = xs[k] - cxs, by = ys[k] - cys;
      cross += ax * by - ay * bx;
      dot += ax * bx + ay * by;
    }
    const double th = std::atan2(cross, dot), ct = std::cos(th), st = std::sin(th);
    double apart = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double ax = xd[k] - cxd, ay = yd[k] - cyd;
      apart = std::max(apart, std::hypot(xs[k] - (cxs + ct * ax - st * ay), ys[k] - (cys + st * ax + ct * ay)));
    }
    std::printf("dynamic relaxation alone, tolerance %.0e: %llu steps (converged %d), %.3g m from the static "
                "result (%.3g of the largest displacement, %.4g m)\n",
                tolerance, static_cast<unsigned long long>(dyn.steps), dyn.converged, apart, apart / moved, moved);
    return apart;
  };
  const double early = distance_after(1000, 1e-9), stopped = distance_after(200000, 1e-9),
               longer = distance_after(200000, 1e-13);
  // Measured: 3.4e-2 of the displacement after 1,000 steps, 1.2e-3 when the kinetic energy test
  // stops it (after 20,000 steps at least) and 1.2e-3 after 200,000 steps: it closes in on the
  // static result and stays there (what is left is the relaxation's own floor, as its slowest
  // mode restarts from rest at every reset).
  EXPECT_LT(stopped, 1e-2 * moved);
  EXPECT_LT(longer, 1e-2 * moved);
  EXPECT_LT(stopped, 0.25 * early);
  EXPECT_LT(longer, 0.25 * early);
}

// The set-up's watch (engine/setup/setup_watch.h): a stop request is polled before each Newton
// step and every 256 relaxation steps, and the progress line names both stages. The oracle:
// the same strip relaxes in 20,000 steps after a static solve (AResumedTemperedPly... in
// checkpoint_test.cpp), so a request already set must end each stage before its first step.
TEST(Prestress, TheSetUpShowsItsProgressAndStopsOnRequest) {
  const SceneSpec spec = load_scene_text(ply_scene(20e6, kStrip, 0.001), "test.toml");
  ::testing::internal::CaptureStderr();
  const World shown = build_world(spec, SetupOptions{StartState::relaxed, SetupWatch{false, nullptr}});
  const std::string line = ::testing::internal::GetCapturedStderr();
  ASSERT_GT(shown.report.relax.steps, 0u);
  EXPECT_NE(line.find("set-up: static solve of the residual stress, round 1, Newton step 1:"), std::string::npos) << line;
  EXPECT_NE(line.find("set-up: relaxing the residual stress, step "), std::string::npos) << line;
  EXPECT_EQ(line.back(), '\n');  // the line is ended once the stage is over

  std::atomic<bool> stop{true};
  ::testing::internal::CaptureStderr();
  const World stopped = build_world(spec, SetupOptions{StartState::relaxed, SetupWatch{false, &stop}});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(stopped.report.relax.stopped);
  EXPECT_EQ(stopped.report.relax.steps, 0u);
  EXPECT_EQ(stopped.report.relax.newton_iterations, 0);

  // The relaxation alone (no static solve), on the unrelaxed world a checkpoint's resume builds.
  World unrelaxed = build_world(spec, SetupOptions{StartState::checkpoint, {}});
  const RelaxReport r = relax_prestress(unrelaxed, spec, kRelaxMaxSteps, kRelaxTolerance, false, SetupWatch{true, &stop});
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.steps, 0u);
  stop = false;
  const RelaxReport cut = relax_prestress(unrelaxed, spec, 600, kRelaxTolerance, false, SetupWatch{true, &stop});
  EXPECT_FALSE(cut.stopped);
  EXPECT_EQ(cut.steps, 600u);  // the cap, below the relaxation's least (20,000 steps): only the cap ended it
}

// The relaxation's steps run on the run's threads (SetupOptions::threads, `shatter run
// --threads`): the relaxed state has the same bits on one and on two (the oracle: the one-thread
// relaxation, as every run's step is the same on any number of threads).
TEST(Prestress, TheRelaxationGivesTheSameBitsOnTwoThreads) {
  const SceneSpec spec = load_scene_text(ply_scene(20e6, kStrip, 0.001), "test.toml");
  World one = build_world(spec), two = build_world(spec, SetupOptions{StartState::relaxed, {}, 2});
  ASSERT_GT(one.report.relax.steps, 0u);
  EXPECT_EQ(one.report.relax.steps, two.report.relax.steps);
  for (const auto& c : testing::differing_columns(one.state, two.state)) ADD_FAILURE() << "state column " << c;
}

// A notched strip pulled apart: the left end held in x, the right end drawn at 0.3 m/s (slowly: the stress rises by E v / c = 4 MPa per wave transit, so the load is nearly uniform along the strip), a notch
// 0.4 mm deep in the bottom face at mid-length (into the compressed surface layer only:
// deeper, its tip would carry the core's tension concentrated and break at rest). Held ends
// carry the field's sigma_xx, so only the notch needs relaxing.
std::size_t fragments_after_pulling(double mid_tension) {
  const std::string notched =
      "{ type = \"polygon\", points = [[0.0, 0.0], [0.0297, 0.0], [0.03, 0.0004], [0.0303, 0.0], [0.06, 0.0], "
      "[0.06, 0.008], [0.0, 0.008]] }";
  const std::string supports =
      "[[supports]]\nbody = \"ply\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.008]\nfix = [\"x\"]\n"
      "[[supports]]\nbody = \"ply\"\nmin = [0.06, 0.0]\nmax = [0.06, 0.008]\nvelocity = [0.3, 0.0]\n"
      "directions = [\"x\"]\n";
  World w = world_from(ply_scene(mid_tension, notched, 0.0008, supports));
  advance(w, static_cast<uint64_t>(3e-4 / w.model.dt), 2, 1000);
  const auto frag = fragments(w.model, w.state);
  std::set<uint32_t> ids(frag.begin(), frag.end());
  std::printf("mid-plane tension %.0f MPa: %zu broken joints, %zu fragments (%zu triangles, %llu steps)\n",
              mid_tension * 1e-6, static_cast<std::size_t>(w.state.events.broken), ids.size(), frag.size(),
              static_cast<unsigned long long>(w.state.step));
  return ids.size();
}

TEST(Prestress, ResidualStressDrivesFragmentation) {
  const std::size_t none = fragments_after_pulling(0), low = fragments_after_pulling(10e6),
                    high = fragments_after_pulling(20e6);
  EXPECT_GE(none, 2u);  // the strip breaks at the notch
  EXPECT_GT(low, none);
  EXPECT_GT(high, low);
}

}  // namespace
}  // namespace shatter
