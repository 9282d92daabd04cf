// The static Newton solve (engine/setup/static_equilibrium.h) against a closed-form equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "engine/setup/static_equilibrium.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::world_from;

// A glass bar (L = 0.1 m, w = 0.01 m, plane stress) hanging from its end x = L under a body
// force g along -x, the end held in x only (free to contract). Uniaxial stress rho g x,
// and the axial displacement u(x) = -rho g (L^2 - x^2) / (2 E) (exact up to the lateral
// term nu rho g y^2 / (2 E), 5e-4 of the tip value here, which the held end suppresses).
TEST(StaticEquilibrium, HangingBarMatchesTheClosedForm) {
  const double L = 0.1, g = 1e4, rho = 2500, E = 70e9;
  const std::string extra =
      fmt::format("[gravity]\nacceleration = [{}, 0.0]\n", -g) +
      fmt::format("[[supports]]\nbody = \"plate\"\nmin = [{0}, 0.0]\nmax = [{0}, 0.01]\nfix = [\"x\"]\n", L);
  World w = world_from(testing::plate_scene(L, 0.01, 0.0025, 1e-4, extra));
  const Model& M = w.model;
  State& S = w.state;
  const StaticReport rep = solve_static_equilibrium(M, S);
  double worst = 0, tip = 0;
  const double scale = rho * g * L * L / (2 * E);
  for (std::size_t k = 0; k < M.nodes.size(); ++k) {
    const double x = M.nodes.x0[k];
    const double exact = -rho * g * (L * L - x * x) / (2 * E);
    worst = std::max(worst, std::abs((S.nodes.x[k] - x) - exact));
    if (x == 0) tip = S.nodes.x[k] - x;
  }
  std::printf("%zu unknowns, %d colours, %d Newton steps (%d rejected), %llu evaluations, %.3g s; largest force "
              "%.3g -> %.3g N/m; tip %.6g m against %.6g m; largest nodal error %.3g of the tip value\n",
              rep.unknowns, rep.colours, rep.iterations, rep.rejected, static_cast<unsigned long long>(rep.evaluations),
              rep.seconds, rep.residual0, rep.residual, tip, -scale, worst / scale);
  EXPECT_TRUE(rep.converged);
  // A linear problem: Newton with the exact Jacobian lands in one step up to the mass term
  // (c / omega_1^2 ~ 3e-7 here, tenfold less each step); a wrong column would leave the
  // residual falling only linearly, far beyond this count.
  EXPECT_LE(rep.iterations, 5);
  // Linear triangles and the quadratic field: nodal error O((h / L)^2) = 6e-4, plus the held
  // end's lateral term 5e-4: a 1 % bound.
  EXPECT_LT(worst, 1e-2 * scale);
}

// A glass block (10 x 5 mm) touching a fixed floor and a fixed ceiling at zero overlap, under
// a body force g downwards. Statics: contact cannot pull, so the floor carries the whole
// weight m g and the ceiling nothing. The pairs of both faces start tied; the ceiling's ties
// pull (the block settles away from it) and are released, after which the ceiling's pairs
// carry exactly zero force. Tolerance: the solve's own, 1e-8 of the start's largest nodal
// force, on the sum of the floor's forces (1e-6 of m g allows for its ~100 nodes).
TEST(StaticEquilibrium, BlockBetweenFloorAndCeilingRestsOnTheFloor) {
  const double g = 1e4;
  const std::string s =
      fmt::format("[time]\nend = 1e-4\n\n") + testing::glass_material() +
      "[[bodies]]\nname = \"floor\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [-0.01, -0.004], max = [0.02, 0.0] }\n"
      "[[bodies]]\nname = \"block\"\nmaterial = \"glass\"\nmesh_size = 0.0025\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.01, 0.005] }\n"
      "[[bodies]]\nname = \"ceiling\"\nmaterial = \"glass\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [-0.01, 0.005], max = [0.02, 0.009] }\n"
      "[[supports]]\nbody = \"floor\"\nmin = [-0.01, -0.004]\nmax = [0.02, 0.0]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"ceiling\"\nmin = [-0.01, 0.005]\nmax = [0.02, 0.009]\nfix = [\"x\", \"y\"]\n" +
      fmt::format("[gravity]\nacceleration = [0.0, {}]\n", -g) +
      "[contact]\npairs = [[\"floor\", \"block\"], [\"ceiling\", \"block\"]]\n";
  World w = world_from(s);
  const Model& M = w.model;
  State& S = w.state;
  const StaticReport rep = solve_static_equilibrium(M, S);
  double weight = 0;
  for (std::size_t k = 0; k < M.nodes.size(); ++k)
    if (M.bodies.name[M.nodes.body[k]] == "block") weight += M.nodes.mass[k] * g;
  // The contact force on the block's nodes, by the body on the other side.
  double floor_fy = 0, ceiling_f = 0;
  for (std::size_t p = 0; p < S.contact.a.size(); ++p) {
    const uint32_t a = S.contact.a[p], b = S.contact.b[p];
    const bool block_first = M.bodies.name[M.triangles.body[a]] == "block";
    const std::string& other = M.bodies.name[M.triangles.body[block_first ? b : a]];
    for (int i = 0; i < 3; ++i) {
      const std::size_t slot = 6 * p + (block_first ? i : 3 + i);
      if (other == "floor") floor_fy += S.contact.fy[slot];
      else ceiling_f += std::hypot(S.contact.fx[slot], S.contact.fy[slot]);
    }
  }
  std::printf("%zu ties, %zu released, %d rounds, %d Newton steps; floor %.9g N/m against m g = %.9g N/m, "
              "ceiling %.3g N/m; largest force %.3g -> %.3g N/m (%.3g by the plain contact force)\n",
              rep.ties, rep.released, rep.rounds, rep.iterations, floor_fy, weight, ceiling_f, rep.residual0,
              rep.residual, rep.residual_contact);
  EXPECT_TRUE(rep.converged);
  EXPECT_GT(rep.ties, 0u);
  EXPECT_GT(rep.released, 0u);  // the ceiling's ties
  EXPECT_EQ(ceiling_f, 0.0);
  EXPECT_NEAR(floor_fy / weight, 1.0, 1e-6);
}

// Without a load nothing moves and the solve takes no step.
TEST(StaticEquilibrium, UnloadedWorldIsLeftAsItIs) {
  World w = world_from(testing::plate_scene(0.05, 0.01, 0.0025, 1e-4));
  const std::vector<double> x = w.state.nodes.x;
  const StaticReport rep = solve_static_equilibrium(w.model, w.state);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(rep.iterations, 0);
  EXPECT_EQ(w.state.nodes.x, x);
}

}  // namespace
}  // namespace shatter
