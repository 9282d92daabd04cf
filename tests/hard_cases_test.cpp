// Hard cases stay numerically stable (issue: accuracy, stability, effects): each checks the
// energy balance against a stated bound, that every value stays finite and that no element
// stays inverted, or else that the run stops with a diagnosis.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include <set>

#include "engine/run/simulation.h"
#include "systems/fracture_update/fracture_update.h"
#include "tests/builders.h"

namespace shatter {
namespace {

using testing::advance;
using testing::energy_balance;
using testing::world_from;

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
    worst = std::max(worst, std::abs(energy_balance(ww.state)));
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
  advance(w, steps, 2, 50, [&](const World& ww, double) { worst = std::max(worst, std::abs(energy_balance(ww.state))); });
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
          [&](const World& ww, double) { worst = std::max(worst, std::abs(energy_balance(ww.state))); });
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

std::string pvb_strip(const std::string& extra_material) {
  return "[time]\nend = 3e-3\n[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
         "idealisation = \"plane_strain\"\ndamping = 0.1\n" + extra_material +
         "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = 0.00076\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.01, 0.00152] }\n"
         "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.00152]\nfix = [\"x\", \"y\"]\n"
         "[[supports]]\nbody = \"strip\"\nmin = [0.01, 0.0]\nmax = [0.01, 0.00152]\nvelocity = [10.0, 0.0]\n";
}

TEST(HardCases, PvbStretchedToFour) {
  // A 10 mm x 1.52 mm strip of the seed's PVB (Mooney-Rivlin, plane strain, tearing at a
  // principal Cauchy stress of 25 MPa, physics.md section 5) pulled to stretch 4 at 10 m/s,
  // at the default safety 0.5 with dt = "auto": stretching shortens the elements' stable
  // step, and the step follows it (engine/run/clock.h). Plane strain loses strong ellipticity at
  // a uniaxial stretch of about 2.65; those elements are counted. The run must finish.
  World w = world_from(pvb_strip("failure_stress = 25e6\n"));
  ASSERT_EQ(w.model.safety, 0.5);
  RunOptions o;
  const RunResult r = run_simulation(w, o, nullptr);  // a RuntimeFailure fails the test
  // The stretch of the pulled end (torn elements leave free nodes that fly off).
  double xmax = 0;
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k)
    if (w.model.nodes.x0[k] == 0.01) xmax = std::max(xmax, w.state.nodes.x[k]);
  std::printf("stretch %.3f, %llu dt changes (last %.3g s of %.3g s), %llu unstable, %llu torn\n", xmax / 0.01,
              static_cast<unsigned long long>(r.dt_changes), w.state.clock.dt, w.model.dt,
              static_cast<unsigned long long>(w.state.energy.unstable_elements),
              static_cast<unsigned long long>(w.state.events.dead));
  EXPECT_NEAR(xmax / 0.01, 4.0, 0.01);
  EXPECT_TRUE(all_finite(w.state));
  EXPECT_EQ(inverted(w), 0u);
  EXPECT_GT(r.dt_changes, 0u);                      // the step followed the shape
  EXPECT_GT(w.state.energy.unstable_elements, 0u);  // beyond 2.65: detected, not silent
  EXPECT_GT(w.state.events.dead, 0u);
}

TEST(HardCases, PvbWithoutTearingCollapsesWhereTheFitLosesEllipticity) {
  // The same strip without tearing: past its ellipticity limit the fit has no stable state,
  // and an element collapses. That is the material, not the step: the collapse comes at the
  // same moment at safety 0.5 and 0.1 (also seen at 0.02 and a fixed dt of 2e-8 s, 1.436 ms),
  // after the elements that lost ellipticity were counted, at a stretch past 2.3 (the
  // fixed step of the safety 0.5 stopped at 1.66 before the step followed the shape).
  std::string why[2];
  double stretch[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    std::string text = pvb_strip("");
    text.replace(text.find("end = "), 0, k == 0 ? "safety = 0.5\n" : "safety = 0.1\n");
    World w = world_from(text);
    RunOptions o;
    try {
      run_simulation(w, o, nullptr);
    } catch (const RuntimeFailure& e) {
      why[k] = e.what();
    }
    for (double x : w.state.nodes.x) stretch[k] = std::max(stretch[k], x / 0.01);
    EXPECT_GT(w.state.energy.unstable_elements, 0u);
  }
  std::printf("safety 0.5: stretch %.4f: %s\nsafety 0.1: stretch %.4f: %s\n", stretch[0], why[0].c_str(), stretch[1],
              why[1].c_str());
  for (int k = 0; k < 2; ++k) {
    EXPECT_NE(why[k].find("triangle 29 of body \"strip\" is inverted"), std::string::npos) << why[k];
    EXPECT_GT(stretch[k], 2.3);
  }
  EXPECT_NEAR(stretch[0], stretch[1], 0.01);  // within 0.1 ms of each other at 10 m/s on 10 mm
}

TEST(HardCases, PvbAtAFixedStepStopsWithTheStepDiagnosis) {
  // A fixed dt is the user's: where stretching takes the current stable step below it, the
  // run stops and names the triangle and a safety that would do (the auto step's half of the
  // initial estimate, here given by hand).
  World probe = world_from(pvb_strip(""));
  std::string text = pvb_strip("");
  text.replace(text.find("end = "), 0, fmt::format("dt = {:.17g}\n", probe.model.dt));
  World w = world_from(text);
  ASSERT_FALSE(w.model.dt_auto);
  RunOptions o;
  std::string why;
  try {
    run_simulation(w, o, nullptr);
  } catch (const RuntimeFailure& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("exceeds the stable step"), std::string::npos) << why;
  EXPECT_NE(why.find("of body \"strip\" in its current shape"), std::string::npos) << why;
  EXPECT_EQ(w.state.clock.changes, 0u);
}

}  // namespace
}  // namespace shatter
