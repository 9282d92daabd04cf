// A flawless interior (materials.NAME.fracture.strength.interior = "flawless"): glass breaks
// at its surface flaws, so a joint that draws none takes no damage until a crack reaches it
// (a neighbouring joint damaged), and past its peaks it stays elastic at the initial stiffness.
// Oracles: a plate pulled well past the interior's strength with unbreakable surfaces breaks no
// joint and keeps the energy balance (the unreached joints' stored energy is the integral of
// their tractions); a crack started at a notch's surface flaw runs through the interior with
// the fracture work per length of the exact energy; the run is the same on 1 and 2 threads and
// on resume.
#include <gtest/gtest.h>

#include <spdlog/fmt/fmt.h>

#include <cmath>

#include "engine/core/state_columns.h"
#include "engine/run/simulation.h"
#include "engine/setup/scene.h"
#include "tests/builders.h"

namespace shatter {
namespace {

// The index of the earliest break event (the first listed of a tie).
std::size_t first_break(const FractureEvents& E) {
  std::size_t first = 0;
  for (std::size_t i = 1; i < E.time.size(); ++i)
    if (E.time[i] < E.time[first]) first = i;
  return first;
}

// `energy` "exact" (the default) or "y_geo" (the given penalty everywhere).
std::string glass(const char* interior, double scale, const char* energy = "exact") {
  return fmt::format(
      "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\nenergy = \"{}\"\n"
      "[materials.glass.fracture.strength]\ndistribution = \"weibull\"\nmodulus = 7.0\nscale = {}\n"
      "flaws = \"surface\"\nreference = 0.01\nseed = 1\ninterior = \"{}\"\n",
      energy, scale, interior);
}

// A 20 x 10 mm plate whose long faces move apart at 0.2 m/s each, to a strain of 1.28e-3
// (E eps = 90 MPa, twice the interior's 45 MPa).
std::string pulled_plate(const char* interior, double scale, const char* energy = "exact") {
  return "[time]\nend = 3.2e-5\n[output]\nseries_every = 1e-6\n" + glass(interior, scale, energy) +
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.02, 0.01] }\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.02, 0.0]\nvelocity = [0.0, -0.2]\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.01]\nmax = [0.02, 0.01]\nvelocity = [0.0, 0.2]\n";
}

// Surfaces drawing about 1e12 Pa (unbreakable here): with a flawless interior no joint takes
// damage although the plate's mean stress passes 1.5 times the 45 MPa, and the energy balance
// closes to 1e-4 of the external work (the bound of Fracture.NotchedPlate..., validation.md).
// The joints are elastic, so all the work done on them is stored: the fracture dissipation
// (work less stored energy) stays within 1e-4 of the external work while they store more than
// 1 % of it. That is the oracle of the stored energy past the peak: with the plateau's psi in
// its place (2/3 f_t o_p + f_t (o - o_p)) the joints stored 0.187 of W instead of 0.199 (measured
// with the exact energy's raised surface joints; under Y-Geo's they store 0.207) and the
// difference showed as dissipation. With a flawed interior the same plate breaks joints.
// Y-Geo's energy keeps every joint at 10 E: the exact energy would give the 1e12 Pa stand-ins
// a penalty some 1e8 times higher (4/3 h f^2 / (G / 2)) and the plate a step 1e4 times shorter.
TEST(FlawlessInterior, APlatePulledPastTheInteriorStrengthBreaksOnlyWhereAFlawIs) {
  World w = testing::world_from(pulled_plate("flawless", 1e12, "y_geo"));
  ASSERT_FALSE(w.state.joints.unreached.empty());
  std::size_t unreached = 0;
  for (uint8_t u : w.state.joints.unreached) unreached += u;
  EXPECT_GT(unreached, 100u);
  RunOptions o;
  o.threads = 2;
  run_simulation(w, o, nullptr);
  double syy = 0;
  for (double s : w.state.triangles.syy) syy += s / static_cast<double>(w.state.triangles.syy.size());
  std::size_t damaged = 0;
  for (uint32_t j = 0; j < w.model.joints.size(); ++j)
    damaged += w.state.joints.dmax0[j] > 0 || w.state.joints.dmax1[j] > 0 || w.state.joints.dmax2[j] > 0;
  const EnergyTotals& e = w.state.energy;
  std::printf("flawless: mean sigma_yy %.4g MPa, %llu broken, %zu damaged, joints store %.3g of W = %.4g J/m, "
              "dissipate %.3g of it, balance %.3g of W\n",
              syy / 1e6, static_cast<unsigned long long>(w.state.events.broken), damaged, e.joint_stored / e.external_work,
              e.external_work, e.dissipated_fracture / e.external_work, testing::energy_balance(w.state) / e.external_work);
  EXPECT_GT(syy, 1.5 * 45e6);
  EXPECT_EQ(w.state.events.broken, 0u);
  EXPECT_EQ(damaged, 0u);
  EXPECT_GT(e.joint_stored, 1e-2 * e.external_work);
  EXPECT_LT(std::abs(testing::energy_balance(w.state)), 1e-4 * e.external_work);
  EXPECT_LT(std::abs(e.dissipated_fracture), 1e-4 * e.external_work);

  World f = testing::world_from(pulled_plate("flawed", 1e12, "y_geo"));
  EXPECT_TRUE(f.state.joints.unreached.empty());
  run_simulation(f, o, nullptr);
  std::printf("flawed: %llu broken\n", static_cast<unsigned long long>(f.state.events.broken));
  EXPECT_GT(f.state.events.broken, 0u);
}

// The V-notched 50 x 25 mm plate of the crack tests (MeshJitter.*), 0.8 mm, pulled apart at
// 0.2 m/s, its surfaces drawing at the scale 30 MPa (m = 7: the notch tip's joints about 43 MPa,
// the weakest of the outer faces' about 24 MPa against a tip stress some 3 times the far field,
// so the tip starts the crack; the draws are fixed by the seed).
std::string notched(const char* interior, double end) {
  return fmt::format("[time]\nend = {}\n[output]\nseries_every = 1e-6\n", end) + glass(interior, 3e7) +
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.0008\n"
         "shape = { type = \"polygon\", points = [[0.0, 0.0], [0.05, 0.0], [0.05, 0.025], [0.0, 0.025], "
         "[0.0, 0.0135], [0.01, 0.0125], [0.0, 0.0115]] }\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.05, 0.0]\nvelocity = [0.0, -0.2]\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.025]\nmax = [0.05, 0.025]\nvelocity = [0.0, 0.2]\n";
}

// The crack from the notch runs through the unreached interior: its first break within 1.5 mm
// of the tip (two elements, as Fracture.NotchedPlate...), its broken joints past x = 40 mm, and
// the work of the broken joints per unit of their length within [5/6 G, G] widened by 1 % (the
// Mode I band of MeshJitter.FractureWorkPerCrackLength and its reasoning).
TEST(FlawlessInterior, ACrackFromANotchRunsThroughTheInteriorWithTheExactEnergy) {
  World w = testing::world_from(notched("flawless", 4.5e-5));
  RunOptions o;
  o.threads = 2;
  run_simulation(w, o, nullptr);
  const auto& E = w.state.events;
  ASSERT_GT(E.time.size(), 20u) << "no crack";
  const std::size_t first = first_break(E);
  EXPECT_LT(std::hypot(E.x[first] - 0.01, E.y[first] - 0.0125), 1.5e-3) << E.x[first] << ", " << E.y[first];
  double far = 0, length = 0, work = 0;
  for (uint32_t j = w.model.crack_begin; j < w.model.crack_end; ++j)
    if (w.state.joints.broken[j]) {
      length += w.model.joints.h0[j];
      work += w.state.joints.work[j];
    }
  for (double x : E.x) far = std::max(far, x);
  std::size_t reached = 0;
  for (uint8_t u : w.state.joints.unreached) reached += !u;
  std::printf("flawless interior: first break (%.4g, %.4g) mm at %.4g us, %zu breaks, farthest x %.4g mm, L %.4g mm, "
              "W_b/L %.4g J/m^2, %zu joints reached or drawing\n",
              E.x[first] * 1e3, E.y[first] * 1e3, E.time[first] * 1e6, E.time.size(), far * 1e3, length * 1e3,
              work / length, reached);
  EXPECT_GT(far, 0.04);
  EXPECT_GE(work / length, 5.0 / 6.0 * 10.0 * 0.99);
  EXPECT_LE(work / length, 10.0 * 1.01);
}

// 1 and 2 threads give every state column the same bits, and a run stopped at half its steps and
// resumed from its checkpoint ends with every column as the straight run's.
TEST(FlawlessInterior, TheSameBitsOnOneAndTwoThreadsAndOnResume) {
  const std::string scene = notched("flawless", 2.2e-5);
  World a = testing::ran(scene, 1), b = testing::ran(scene, 2);
  ASSERT_GT(a.state.events.broken, 5u) << "no crack: the test would compare little";
  for (const auto& c : testing::differing_columns(a.state, b.state)) ADD_FAILURE() << "state column " << c << " differs";
  World resumed = testing::resumed_at_half(scene, 2, 1, "shatter_flawless");
  for (const auto& c : testing::differing_columns(a.state, resumed.state))
    ADD_FAILURE() << "resumed: state column " << c << " differs";
}

// distribution = "fixed" (the deterministic beam scenes): the surface joints are every joint at
// the surface not parallel to it, each keeps tensile_strength, and the others are flawless. The
// Weibull form draws at one of them per surface node, the most nearly normal (strength.h): a
// subset, the rest flawless too. Pulled past 45 MPa, the plate's first broken joint is a
// surface joint.
TEST(FlawlessInterior, AFixedStrengthMarksTheSurfaceJointsTheWeibullFormDraws) {
  std::string fixed = pulled_plate("flawless", 6e7);
  const std::size_t a = fixed.find("distribution = \"weibull\""), b = fixed.find("flaws = ");
  fixed.replace(a, b - a, "distribution = \"fixed\"\n");
  const std::string drawn = "reference = 0.01\nseed = 1\n";
  fixed.erase(fixed.find(drawn), drawn.size());
  World f = testing::world_from(fixed), w = testing::world_from(pulled_plate("flawless", 6e7));
  const JointModel &F = f.model.joints, &W = w.model.joints;
  ASSERT_EQ(F.size(), W.size());
  std::size_t surface = 0, drawing = 0;
  for (uint32_t j = f.model.crack_begin; j < f.model.crack_end; ++j) {
    if (W.flaw_share[j] > 0) EXPECT_GT(F.flaw_share[j], 0.0) << "joint " << j << " draws but is not a surface joint";
    EXPECT_EQ(F.flawless[j], !(F.flaw_share[j] > 0)) << "joint " << j;
    EXPECT_EQ(W.flawless[j], !(W.flaw_share[j] > 0)) << "joint " << j;
    EXPECT_EQ(F.f_t[j], 45e6) << "joint " << j;
    surface += F.flaw_share[j] > 0;
    drawing += W.flaw_share[j] > 0;
  }
  EXPECT_GT(drawing, 20u);
  EXPECT_LT(drawing, surface) << "the Weibull form should leave the slanted surface joints out";
  EXPECT_LT(surface, (f.model.crack_end - f.model.crack_begin) / 4);
  RunOptions o;
  o.threads = 2;
  run_simulation(f, o, nullptr);
  const auto& E = f.state.events;
  ASSERT_GT(E.time.size(), 0u) << "the plate passed 45 MPa and broke nothing";
  const std::size_t first = first_break(E);
  std::printf("fixed: %zu surface joints, %zu breaks, the first at (%.4g, %.4g) mm, %.4g us, joint %u\n", surface,
              E.time.size(), E.x[first] * 1e3, E.y[first] * 1e3, E.time[first] * 1e6, E.joint[first]);
  EXPECT_GT(F.flaw_share[E.joint[first]], 0.0) << "the first break is an interior joint";
}

TEST(FlawlessInterior, AFixedStrengthNamesTheKeysItHasNoUseFor) {
  std::string scene = pulled_plate("flawless", 6e7);
  scene.replace(scene.find("distribution = \"weibull\""), 24, "distribution = \"fixed\"");
  try {
    load_scene_text(scene, "p.toml", {});
    FAIL() << "a fixed strength with a modulus was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("materials.glass.fracture.strength.modulus"), std::string::npos) << e.what();
  }
}

TEST(FlawlessInterior, AFlawlessInteriorWithVolumeFlawsNamesTheKey) {
  std::string scene = pulled_plate("flawless", 6e7);
  scene.replace(scene.find("flaws = \"surface\""), 17, "flaws = \"volume\"");
  try {
    load_scene_text(scene, "p.toml", {});
    FAIL() << "a flawless interior with volume flaws was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("materials.glass.fracture.strength.interior"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shatter
