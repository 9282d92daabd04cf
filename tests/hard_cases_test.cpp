// Hard cases stay numerically stable (issue: accuracy, stability, effects): each checks the
// energy balance against a stated bound, that every value stays finite and that no element
// stays inverted, or else that the run stops with a diagnosis.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include <set>

#include "engine/simulation.h"
#include "systems/fracture_update/fracture_update.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::advance;
using testing::world_from;

double balance(const State& s) {
  const EnergyTotals& e = s.energy;
  return (s.kinetic0 + s.energy0 + e.external_work + e.gravity_work) -
         (e.kinetic + e.strain + e.dissipated_damping + e.joint_stored + e.dissipated_fracture + e.contact +
          e.dissipated_friction);
}

bool all_finite(const State& s) {
  for (const auto* v : {&s.nodes.x, &s.nodes.y, &s.nodes.vx, &s.nodes.vy})
    for (double d : *v)
      if (!std::isfinite(d)) return false;
  return true;
}

// Triangles (alive) with a non-positive signed area in the current configuration.
std::size_t inverted(const World& w) {
  const auto& T = w.model.triangles;
  const auto& x = w.state.nodes.x;
  const auto& y = w.state.nodes.y;
  std::size_t n = 0;
  for (std::size_t t = 0; t < T.size(); ++t) {
    if (!w.state.triangles.alive[t]) continue;
    const double a = (x[T.n1[t]] - x[T.n0[t]]) * (y[T.n2[t]] - y[T.n0[t]]) -
                     (x[T.n2[t]] - x[T.n0[t]]) * (y[T.n1[t]] - y[T.n0[t]]);
    n += a <= 0;
  }
  return n;
}

TEST(HardCases, SliverElementsAtNearlyTheEstimatedStepFor1e5Steps) {
  // A 200 mm x 5 mm glass bar meshed at 100 mm: triangles of aspect ratio 20, with crack
  // joints on every edge (penalty 10 E), undamped. Left end held, right end pulled at 1 m/s
  // for 10 us, then free: 1e5 steps at 0.95 of the estimated stable step.
  const std::string extra =
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.005]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.2, 0.0]\nmax = [0.2, 0.005]\nvelocity = [1.0, 0.0]\nuntil = 1e-5\n";
  std::string text = testing::plate_scene(0.2, 0.005, 0.1, 1.0, extra);
  text.replace(text.find("[time]\n"), 7, "[time]\nsafety = 0.95\n");
  World w = world_from(text);
  double longest = 0, shortest = 1e9;
  for (std::size_t t = 0; t < w.model.triangles.size(); ++t) {
    longest = std::max(longest, w.model.triangles.h[t]);
    shortest = std::min(shortest, w.model.triangles.area0[t]);
  }
  ASSERT_GE(w.model.joints.size(), 1u);
  double worst = 0, work = 0;
  advance(w, 100000, 2, 500, [&](const World& ww, double) {
    worst = std::max(worst, std::abs(balance(ww.state)));
    work = std::max(work, std::abs(ww.state.energy.external_work));
  });
  std::printf("%zu triangles (aspect ratio 20), %zu joints, dt %.4g s (0.95 of %.4g): balance error %.3g of W = %.4g J/m\n",
              w.model.triangles.size(), w.model.joints.size(), w.model.dt, w.model.dt_stable, worst / work, work);
  EXPECT_TRUE(all_finite(w.state));
  EXPECT_EQ(inverted(w), 0u);
  // Undamped, no fracture expected at this load: the scheme's error, O(dt^2) and bounded
  // (the elastic vibration test's bound, 1e-3 of W).
  EXPECT_LT(worst, 1e-3 * work);
}

TEST(HardCases, ImpactAt50MetresPerSecond) {
  // A steel impactor (10 mm head) into a 60 mm x 8 mm glass plate at 50 m/s, ten times the
  // seed's speed: fracture, contact, friction. 60 us.
  const std::string text = fmt::format(
      "[time]\nend = 6e-5\n{}"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[materials.steel]\ndensity = 7850.0\nyoung = 200e9\npoisson = 0.3\n"
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
      "shape = {{ type = \"rectangle\", min = [-0.03, 0.0], max = [0.03, 0.008] }}\n"
      "[[bodies]]\nname = \"impactor\"\nmaterial = \"steel\"\nmesh_size = 0.001\nvelocity = [0.0, -50.0]\n"
      "shape = {{ type = \"impactor\", tip = [0.0, 0.00805], width = 0.02, height = 0.02, radius = 0.01 }}\n"
      "[contact]\nfriction = 0.2\n"
      "[[supports]]\nbody = \"plate\"\nmin = [-0.03, 0.0]\nmax = [-0.025, 0.0]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.025, 0.0]\nmax = [0.03, 0.0]\nfix = [\"x\", \"y\"]\n",
      testing::glass_material("glass", 0.1));
  World w = world_from(text);
  double worst = 0;
  const uint64_t steps = static_cast<uint64_t>(6e-5 / w.model.dt);
  advance(w, steps, 2, 50, [&](const World& ww, double) { worst = std::max(worst, std::abs(balance(ww.state))); });
  const double input = w.state.kinetic0;
  std::printf("%llu steps: %llu joints broken, balance error %.3g of the impact energy %.4g J/m, %zu inverted\n",
              static_cast<unsigned long long>(steps), static_cast<unsigned long long>(w.state.events.broken),
              worst / input, input, inverted(w));
  EXPECT_TRUE(all_finite(w.state));
  EXPECT_GT(w.state.events.broken, 0u);
  EXPECT_EQ(inverted(w), 0u);
  EXPECT_LT(worst, 0.02 * input);  // the beam's bound (issue: laminated glass beam)
}

TEST(HardCases, MassiveFragmentation) {
  // A 40 mm x 10 mm glass plate (0.4 mm mesh, 6,196 triangles) thrown at 30 m/s onto a held
  // steel block: the impact stress rho c v = 405 MPa is nine times the strength. 30 us.
  const std::string text =
      "[time]\nend = 3e-5\n" + testing::glass_material("glass", 0.1) +
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[materials.steel]\ndensity = 7850.0\nyoung = 200e9\npoisson = 0.3\n"
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.0004\nvelocity = [0.0, -30.0]\n"
      "shape = { type = \"rectangle\", min = [-0.02, 0.00005], max = [0.02, 0.01005] }\n"
      "[[bodies]]\nname = \"wall\"\nmaterial = \"steel\"\nmesh_size = 0.002\n"
      "shape = { type = \"rectangle\", min = [-0.03, -0.01], max = [0.03, 0.0] }\n"
      "[contact]\nfriction = 0.2\n"
      "[[supports]]\nbody = \"wall\"\nmin = [-0.03, -0.01]\nmax = [0.03, -0.01]\nfix = [\"x\", \"y\"]\n";
  World w = world_from(text);
  double worst = 0;
  advance(w, static_cast<uint64_t>(3e-5 / w.model.dt), 2, 100,
          [&](const World& ww, double) { worst = std::max(worst, std::abs(balance(ww.state))); });
  const auto frag = fragments(w.model, w.state);
  std::set<uint32_t> ids;
  for (std::size_t t = 0; t < frag.size(); ++t)
    if (w.model.triangles.body[t] == 0) ids.insert(frag[t]);
  const double input = w.state.kinetic0;
  std::printf("%zu fragments, %llu joints broken, balance error %.3g of the impact energy %.4g J/m, %zu inverted\n",
              ids.size(), static_cast<unsigned long long>(w.state.events.broken), worst / input, input, inverted(w));
  EXPECT_GE(ids.size(), 1000u);
  EXPECT_TRUE(all_finite(w.state));
  EXPECT_EQ(inverted(w), 0u);
  EXPECT_LT(worst, 0.02 * input);  // the beam's bound
}

TEST(HardCases, PvbStretchedToFour) {
  // A 10 mm x 1.52 mm PVB strip (the seed's Mooney-Rivlin, plane strain) pulled to stretch 4
  // at 10 m/s, at 0.1 of the initial stable step (stretching shortens it). Plane strain loses strong ellipticity at a uniaxial stretch of about 2.65
  // (physics.md section 5): the run must either finish with those elements counted (and a
  // finite state), or stop with a diagnosis naming the element; never finish silently.
  const std::string text =
      "[time]\nend = 3e-3\nsafety = 0.1\n[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
      "idealisation = \"plane_strain\"\ndamping = 0.1\n"
      "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = 0.00076\n"
      "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.01, 0.00152] }\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.00152]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.01, 0.0]\nmax = [0.01, 0.00152]\nvelocity = [10.0, 0.0]\n";
  World w = world_from(text);
  RunOptions o;
  std::string failure;
  try {
    run_simulation(w, o, nullptr);
  } catch (const RuntimeFailure& e) {
    failure = e.what();
  }
  double xmax = 0;
  for (double x : w.state.nodes.x) xmax = std::max(xmax, x);
  std::printf("stretch reached %.3f; %s%s\n", xmax / 0.01,
              failure.empty() ? "finished, unstable elements counted: " : "stopped: ",
              failure.empty() ? std::to_string(w.state.energy.unstable_elements).c_str() : failure.c_str());
  if (failure.empty()) {
    EXPECT_NEAR(xmax / 0.01, 4.0, 0.01);
    EXPECT_TRUE(all_finite(w.state));
    EXPECT_GT(w.state.energy.unstable_elements, 0u);  // beyond 2.65: detected, not silent
  } else {
    EXPECT_NE(failure.find("triangle"), std::string::npos) << failure;  // names the entity
    EXPECT_GT(xmax / 0.01, 2.0);
  }
}

}  // namespace
}  // namespace shatter
