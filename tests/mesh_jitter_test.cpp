// Randomised meshes (engine/setup/mesh_jitter.h): the outline, the area and the quality bound
// are kept, the mesh is a function of its seed, and a Mode I crack runs where the load, not
// the mesh, sends it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <spdlog/fmt/fmt.h>

#include "engine/run/simulation.h"
#include "engine/setup/mesh_jitter.h"
#include "engine/setup/mesher.h"
#include "engine/setup/scene.h"
#include "tests/builders.h"

namespace shatter {
namespace {

double area(const RawMesh& m) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangles(); ++t) {
    const uint32_t* n = &m.tri[3 * t];
    a += 0.5 * std::abs((m.x[n[1]] - m.x[n[0]]) * (m.y[n[2]] - m.y[n[0]]) - (m.x[n[2]] - m.x[n[0]]) * (m.y[n[1]] - m.y[n[0]]));
  }
  return a;
}

// The plate keeps its outline (every node on x = 0, W or y = 0, H stays put) and its area
// (to round-off: 1e-12 of it), most interior nodes move (the checks refuse few moves), no
// triangle falls below min(0.5, the lowest quality before), the same seed gives the same
// nodes and another seed other nodes.
TEST(MeshJitter, KeepsTheOutlineTheAreaAndTheQualityBound) {
  const double W = 0.05, H = 0.02;
  const RawMesh base = testing::gmsh_plate(W, H, 0.002);
  RawMesh a = base, b = base, c = base;
  const JitterReport ra = jitter_mesh(a, 3, 0);
  jitter_mesh(b, 3, 0);
  jitter_mesh(c, 4, 0);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
  std::size_t interior = 0, moved = 0;
  for (std::size_t n = 0; n < base.x.size(); ++n) {
    const bool edge = base.x[n] == 0 || base.x[n] == W || base.y[n] == 0 || base.y[n] == H;
    if (edge) {
      EXPECT_EQ(a.x[n], base.x[n]);
      EXPECT_EQ(a.y[n], base.y[n]);
      continue;
    }
    ++interior;
    moved += a.x[n] != base.x[n] || a.y[n] != base.y[n];
  }
  EXPECT_EQ(moved, ra.moved);
  EXPECT_GT(static_cast<double>(moved), 0.9 * static_cast<double>(interior));
  EXPECT_NEAR(area(a), W * H, 1e-12 * W * H);
  EXPECT_GE(ra.min_quality_after, std::min(0.5, ra.min_quality_before) - 1e-12);
  std::printf("%zu interior nodes, %zu moved, %zu kept; quality min %.3f before, %.3f after\n", interior, ra.moved, ra.kept,
              ra.min_quality_before, ra.min_quality_after);
}

// The 50 x 25 mm glass plate with a V notch at mid-height of the two crack tests, at 0.8 mm with
// the given mesh seed, its long faces moved apart at 0.2 m/s and along at +-vx (0: Mode I).
std::string notched_plate(uint64_t seed, double vx, double end, const char* jitter = "moves") {
  return fmt::format(
      "[time]\nend = {}\n[output]\nseries_every = 1e-6\n"
      "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
      "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.0008\nmesh_seed = {}\nmesh_jitter = \"{}\"\n"
      "shape = {{ type = \"polygon\", points = [[0.0, 0.0], [0.05, 0.0], [0.05, 0.025], [0.0, 0.025], "
      "[0.0, 0.0135], [0.01, 0.0125], [0.0, 0.0115]] }}\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.05, 0.0]\nvelocity = [{}, -0.2]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.025]\nmax = [0.05, 0.025]\nvelocity = [{}, 0.2]\n",
      end, seed, jitter, vx == 0 ? 0.0 : -vx, vx);
}

// Runs the scene and fits a line through its first `count` breaks in x in (x_from, x_to): the
// crack's direction in degrees (-1000 when fewer breaks came).
double crack_direction(const std::string& scene, double x_from, double x_to, int count) {
  World w = testing::world_from(scene);
  RunOptions o;
  o.threads = 2;
  run_simulation(w, o, nullptr);
  const auto& E = w.state.events;
  std::vector<std::size_t> order(E.time.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return E.time[a] < E.time[b]; });
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i : order) {
    if (E.x[i] <= x_from || E.x[i] >= x_to || n == count) continue;
    sx += E.x[i], sy += E.y[i], sxx += E.x[i] * E.x[i], sxy += E.x[i] * E.y[i];
    ++n;
  }
  if (n < count) return -1000;
  return std::atan((n * sxy - sx * sy) / (n * sxx - sx * sx)) * 180 / M_PI;
}

// A 50 x 25 mm glass plate with a V notch at mid-height, pulled apart on its long faces
// (Mode I): over mesh seeds 1-5 at 0.8 mm the crack's first 20 breaks beyond the tip run
// along the notch's bisector (0 degrees). Tolerance: a line fitted through breaks scattered
// by about one element (0.8 mm) over the first 10 mm is good to atan(0.8 / 10) = 4.6 deg;
// each seed within twice that, their mean within it.
// Both jitters: mesh_seed's moves and mesh_jitter = "delaunay" (its defaults).
TEST(MeshJitter, ModeICrackRunsAlongTheNotchOverFiveSeeds) {
  for (const char* jitter : {"moves", "delaunay"}) {
    double sum = 0;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const double angle = crack_direction(notched_plate(seed, 0.0, 2.2e-5, jitter), 0.0105, 0.025, 20);
      ASSERT_GT(angle, -999) << jitter << " seed " << seed << ": the crack did not run 20 joints past the notch";
      std::printf("%s, mesh seed %llu: first 20 breaks past the tip run at %.2f deg\n", jitter,
                  static_cast<unsigned long long>(seed), angle);
      EXPECT_LT(std::abs(angle), 9.2) << jitter << " seed " << seed;
      sum += angle;
    }
    EXPECT_LT(std::abs(sum / 5), 4.6) << jitter;
  }
}

// The same plate under mixed-mode loading: its long faces also sheared (the top moved +x, the
// bottom -x, as fast as they are pulled apart). With the faces held in both directions the far
// field is sigma_yy = E eps / (1 - nu^2), tau_xy = G gamma, eps = gamma, so tau / sigma =
// (1 - nu) / 2 = 0.4 and, for the edge notch, K_II / K_I = 0.4. Oracles for the crack's first 20
// breaks past the tip, over mesh seeds 1-5: it leaves the notch between the maximum
// tangential stress kink of that mode mix, 2 atan((K_I / K_II - sqrt((K_I / K_II)^2 + 8)) / 4)
// = -35.4 deg, and the direction normal to the far field's largest principal stress,
// -(90 deg - atan(lambda_1 / tau)) = -19.3 deg, to which a Mode I path turns. The mean over the
// five seeds lies in that band widened by the Mode I test's tolerance on a mean (4.6 deg), each
// seed in it widened by twice that (9.2 deg).
TEST(MeshJitter, MixedModeCrackKinksBetweenTheTipAndTheFarFieldDirections) {
  const double kink = 2 * std::atan((2.5 - std::sqrt(2.5 * 2.5 + 8)) / 4) * 180 / M_PI;
  const double lambda1 = 0.5 * (1 + std::sqrt(1 + 4 * 0.4 * 0.4));
  const double far = -(90 - std::atan(lambda1 / 0.4) * 180 / M_PI);
  EXPECT_NEAR(kink, -35.4, 0.05);
  EXPECT_NEAR(far, -19.3, 0.05);
  for (const char* jitter : {"moves", "delaunay"}) {
    double sum = 0;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const double angle = crack_direction(notched_plate(seed, 0.2, 2.6e-5, jitter), 0.0105, 1.0, 20);
      ASSERT_GT(angle, -999) << jitter << " seed " << seed << ": the crack did not run 20 joints past the notch";
      std::printf("%s, mesh seed %llu: first 20 breaks past the tip run at %.2f deg (band %.1f to %.1f)\n", jitter,
                  static_cast<unsigned long long>(seed), angle, kink, far);
      EXPECT_GT(angle, kink - 9.2) << jitter << " seed " << seed;
      EXPECT_LT(angle, far + 9.2) << jitter << " seed " << seed;
      sum += angle;
    }
    EXPECT_GT(sum / 5, kink - 4.6) << jitter;
    EXPECT_LT(sum / 5, far + 4.6) << jitter;
  }
}

TEST(MeshJitter, BadSeedNamesTheLineAndTheKey) {
  try {
    load_scene_text(testing::plate_scene(0.01, 0.01, 0.002, 1e-6) + "", "p.toml", {"bodies.plate.mesh_seed=1.5"});
    FAIL() << "a fractional mesh_seed was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bodies[0].mesh_seed: must be a whole number"), std::string::npos) << e.what();
  }
}

// mesh_altitude_floor: a fraction in [0, 1], and only with mesh_jitter = "delaunay".
TEST(MeshJitter, BadAltitudeFloorNamesTheKey) {
  const std::string scene = testing::plate_scene(0.01, 0.01, 0.002, 1e-6);
  auto message = [&](std::vector<std::string> sets) {
    try {
      load_scene_text(scene, "p.toml", sets);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string jitter = "bodies.plate.mesh_jitter=delaunay";
  EXPECT_NE(message({jitter, "bodies.plate.mesh_altitude_floor=1.5"}).find("bodies[0].mesh_altitude_floor: must lie in [0, 1]"),
            std::string::npos);
  EXPECT_NE(message({"bodies.plate.mesh_altitude_floor=0.5"}).find("applies only with mesh_jitter = \"delaunay\""),
            std::string::npos);
  EXPECT_EQ(message({jitter, "bodies.plate.mesh_altitude_floor=0.5"}), "accepted");
}

}  // namespace
}  // namespace shatter

namespace shatter {
namespace {

// The Mode I plate pulled until the crack has crossed it: the fracture work per unit crack
// length. W_b is the work done on the broken joints, L their length (the path, not its
// projection); W_d the work left in joints damaged beside the path.
struct CrackWork {
  double length = 0, broken_work = 0, damaged_work = 0;
  std::size_t broken = 0;
};
CrackWork crack_work(const std::string& scene) {
  World w = testing::world_from(scene);
  RunOptions o;
  o.threads = 2;
  run_simulation(w, o, nullptr);
  const auto& J = w.model.joints;
  const auto& S = w.state.joints;
  CrackWork c;
  for (uint32_t j = w.model.crack_begin; j < w.model.crack_end; ++j) {
    if (S.broken[j]) {
      c.length += J.h0[j];
      c.broken_work += S.work[j];
      ++c.broken;
    } else if (S.dmax0[j] > 0 || S.dmax1[j] > 0 || S.dmax2[j] > 0) {
      c.damaged_work += S.work[j] - S.stored[j];
    }
  }
  return c;
}

// The work of the broken joints per unit of their length over mesh seeds 1-5 at 0.8 and 0.4 mm,
// each within [lo, hi] G; returns the two sizes' means.
std::array<double, 2> work_per_length(double shear_v, double lo, double hi, const char* name, const char* jitter = "moves") {
  constexpr double kG = 10.0;
  std::array<double, 2> mean{0, 0};
  int k = 0;
  for (double h : {0.0008, 0.0004}) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      std::string s = notched_plate(seed, shear_v, 4.5e-5, jitter);
      s.replace(s.find("mesh_size = 0.0008"), 18, fmt::format("mesh_size = {}", h));
      const CrackWork c = crack_work(s);
      EXPECT_GT(c.length, 0.04) << name << ": the crack should cross the plate's 40 mm beyond the notch";
      const double wl = c.length > 0 ? c.broken_work / c.length : 0.0;
      std::printf("%s (%s), h %.2g mm, seed %llu: %zu broken, L %.4g mm, W_b/L %.4g, W_d/L %.4g J/m^2\n", name, jitter, h * 1e3,
                  static_cast<unsigned long long>(seed), c.broken, c.length * 1e3, wl,
                  c.length > 0 ? c.damaged_work / c.length : 0.0);
      EXPECT_GE(wl, lo * kG * 0.99) << name << " h " << h << " seed " << seed;
      EXPECT_LE(wl, hi * kG * 1.01) << name << " h " << h << " seed " << seed;
      mean[k] += wl / 5;
    }
    ++k;
  }
  std::printf("%s: mean W_b/L %.4g J/m^2 at 0.8 mm, %.4g at 0.4 mm\n", name, mean[0], mean[1]);
  return mean;
}

// The notched plate pulled on to 45 us, when its cracks (branched: 100-160 mm of broken
// joints) have crossed it. Oracle for the work of the broken joints per unit of their length,
// W_b / L: a joint is retired when two of its three points reach D = 1, each such point having
// worked G over its Simpson share (the exact energy, G_I = G_II = G here), widened by the 1 % of
// the exact-energy test (DiscreteCrack.DissipatedEnergyPerUnitLength).
// - Mode I: the opening is linear along a joint, so the midpoint is never the last to fail; the
//   one that may lag is an end, share 1/6: 5/6 G <= W_b / L <= G.
// - Mixed mode (the faces also sheared): a point on a mixed path works up to sqrt(2) G (at 45
//   degrees both tractions follow z(D) over an elliptic D), and with the two ends at different
//   mixes the midpoint may be the last, share 2/3: 1/3 G <= W_b / L <= sqrt(2) G.
// Mesh independence: in each loading the two sizes' means within 5 % of G (measured: Mode I
// 8.74 against 8.84 J/m^2, mixed 8.79 against 8.83; a small dependence remains in Mode I, its
// cause not measured). The work left in joints damaged beside the path, W_d / L, is printed.
TEST(MeshJitter, FractureWorkPerCrackLength) {
  const auto mode_i = work_per_length(0.0, 5.0 / 6.0, 1.0, "Mode I");
  EXPECT_NEAR(mode_i[0], mode_i[1], 0.5);
  const auto mixed = work_per_length(0.2, 1.0 / 3.0, std::sqrt(2.0), "mixed mode");
  EXPECT_NEAR(mixed[0], mixed[1], 0.5);
}

// The same oracles on the new triangulation (mesh_jitter = "delaunay", its defaults; measured:
// Mode I 8.81 against 8.89 J/m^2, mixed 8.77 against 8.89, every seed within its band).
TEST(MeshJitter, FractureWorkPerCrackLengthOnTheNewTriangulation) {
  const auto mode_i = work_per_length(0.0, 5.0 / 6.0, 1.0, "Mode I", "delaunay");
  EXPECT_NEAR(mode_i[0], mode_i[1], 0.5);
  const auto mixed = work_per_length(0.2, 1.0 / 3.0, std::sqrt(2.0), "mixed mode", "delaunay");
  EXPECT_NEAR(mixed[0], mixed[1], 0.5);
}

}  // namespace
}  // namespace shatter
