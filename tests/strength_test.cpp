// Drawn joint strengths (engine/setup/strength.h) against the Weibull weakest link of a glass
// bar's free surface: P(the bar survives a uniform sigma) = exp(-(S / S_ref) (sigma / sigma_0)^m),
// S its surface (2 L in 2D), whose mean and standard deviation are closed forms below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <spdlog/fmt/fmt.h>

#include "engine/setup/scene.h"
#include "engine/setup/draw.h"
#include "engine/setup/strength.h"
#include "tests/builders.h"

namespace shatter {
namespace {

constexpr double kL = 0.04, kH = 0.004;             // the bar, m
constexpr double kM = 6.0, kScale = 5e7, kRef = 0.01;  // Weibull modulus, sigma_0 (Pa), S_ref (m)
constexpr double kInterior = 5e8;                   // the joints that draw nothing: 10 sigma_0, never first
// Y-Geo's softening (energy = "y_geo") keeps every joint at the material's penalty, 10 E: with
// the exact energy the interior's 500 MPa stand-in would take a penalty 190 E and the drawn
// surface joints 10 E, and that difference in the joints' compliance, not the draw, would set
// where the bar first yields. These tests are of the strength draw, which both laws share.

// The bar pulled along x: the left end held in x (and one corner in y), the right end moving
// at v; a stress sensor in the middle.
std::string bar_scene(double mesh, double v, double end, uint64_t seed, const std::string& flaws = "surface") {
  const std::string extra = fmt::format(
      "[materials.glass.fracture]\ntensile_strength = {:.17g}\nfracture_energy = 10.0\nenergy = \"y_geo\"\n"
      "[materials.glass.fracture.strength]\nmodulus = {}\nscale = {:.17g}\nflaws = \"{}\"\nreference = {}\nseed = {}\n"
      "[output]\nseries_every = 1e-6\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, {}]\nfix = [\"x\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.0]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [{}, 0.0]\nmax = [{}, {}]\nvelocity = [{}, 0.0]\ndirections = [\"x\"]\n"
      "[[sensors]]\nname = \"mid\"\npoint = [{}, {}]\nquantities = [\"stress\"]\n",
      kInterior, kM, kScale, flaws, kRef, seed, kH, kL, kL, kH, v, 0.5 * kL, 0.5 * kH);
  return testing::plate_scene(kL, kH, mesh, end, extra);
}

// The uniform sigma_xx at which a joint first reaches a peak: its normal traction is sigma n_x^2
// and its shear sigma |n_x n_y|, against f_t and f_s (the pre-peak law's maxima). Returns the
// bar's smallest such sigma and the joint that has it.
std::pair<double, uint32_t> first_peak_stress(const Model& M) {
  const auto& J = M.joints;
  double best = INFINITY;
  uint32_t at = 0;
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    const double ux = M.nodes.x0[J.i1[j]] - M.nodes.x0[J.i0[j]], uy = M.nodes.y0[J.i1[j]] - M.nodes.y0[J.i0[j]];
    const double nx = std::abs(uy) / std::hypot(ux, uy), ny = std::abs(ux) / std::hypot(ux, uy);
    const double s = std::min(J.f_t[j] / (nx * nx), J.f_s[j] / (nx * ny));
    if (s < best) best = s, at = j;
  }
  return {best, at};
}

struct Weibull {
  double mean, sd;
  double cdf(double s) const { return 1.0 - std::exp(-(2 * kL / kRef) * std::pow(s / kScale, kM)); }
};
Weibull bar_oracle() {
  const double s = kScale * std::pow(kRef / (2 * kL), 1.0 / kM);
  const double g1 = std::tgamma(1 + 1 / kM), g2 = std::tgamma(1 + 2 / kM);
  return {s * g1, s * std::sqrt(g2 - g1 * g1)};
}

TEST(Strength, UniformVariatesAreUniformAndRepeatable) {
  // 1e5 draws: mean 1/2 and variance 1/12 within 5 standard errors (sd of the mean 0.29/316,
  // of the variance about 0.0745/316); the same (seed, stream, index) gives the same bits.
  const int n = 100000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform_draw(7, 2, i);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * 0.2887 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0 / 12, 5 * 0.0745 / std::sqrt(n));
  EXPECT_EQ(uniform_draw(7, 2, 11), uniform_draw(7, 2, 11));
  EXPECT_NE(uniform_draw(7, 2, 11), uniform_draw(8, 2, 11));
  EXPECT_NE(uniform_draw(7, 2, 11), uniform_draw(7, 3, 11));
}

// The surface shares weighted by c^(2m) sum to the free surface on any mesh, each on the most
// nearly normal joint at a face node, and the bar's
// first-peak stress over 400 seeds follows the weakest link of its surface at both sizes:
// mean within 4 standard errors (sd / 20), standard deviation within 4 of its standard errors
// (about sd / sqrt(2 n)), and the Kolmogorov-Smirnov distance below 1.63 / sqrt(n) (the 1 %
// level).
TEST(Strength, BarSurfaceWeakestLinkDoesNotDependOnTheMesh) {
  const Weibull w = bar_oracle();
  const int n = 400;
  std::vector<double> means;
  for (double mesh : {0.002, 0.0005}) {
    SceneSpec spec = load_scene_text(bar_scene(mesh, 0.02, 1e-6, 1), "bar.toml");
    World world = build_world(spec);
    Model& M = world.model;
    double weighted = 0;
    const auto& J = M.joints;
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
      if (!(J.flaw_share[j] > 0)) continue;
      const double ux = M.nodes.x0[J.i1[j]] - M.nodes.x0[J.i0[j]], uy = M.nodes.y0[J.i1[j]] - M.nodes.y0[J.i0[j]];
      weighted += J.flaw_share[j] * std::pow(std::abs(uy) / std::hypot(ux, uy), 2 * kM);
    }
    EXPECT_NEAR(weighted, 2 * kL, 1e-12) << "mesh " << mesh;  // the top and bottom faces
    // Each drawing joint is the most nearly normal joint at one of its ends on a face (the
    // rule of strength.h), so no joint draws because it barely faces the surface.
    std::map<uint32_t, double> best;  // face node -> the largest |sin| of its joints to the face
    auto sine = [&](uint32_t j) {
      const double ux = M.nodes.x0[J.i1[j]] - M.nodes.x0[J.i0[j]], uy = M.nodes.y0[J.i1[j]] - M.nodes.y0[J.i0[j]];
      return std::abs(uy) / std::hypot(ux, uy);
    };
    auto on_face = [&](uint32_t n) { return M.nodes.y0[n] == 0.0 || M.nodes.y0[n] == kH; };
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
      for (uint32_t n : {J.i0[j], J.i1[j]})
        if (on_face(n)) best[n] = std::max(best[n], sine(j));
    std::size_t drawing = 0;
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
      if (!(J.flaw_share[j] > 0)) continue;
      ++drawing;
      bool wins = false;
      for (uint32_t n : {J.i0[j], J.i1[j]}) wins = wins || (on_face(n) && sine(j) == best[n]);
      EXPECT_TRUE(wins) << "joint " << j << " draws but is not the most nearly normal at a face node";
    }
    EXPECT_GT(drawing, 0u);
    EXPECT_LE(drawing, best.size()) << "at most one drawing joint per face node";
    std::vector<double> s(n);
    for (int k = 0; k < n; ++k) {
      spec.materials[0].fracture.strength.seed = static_cast<uint64_t>(k + 1);
      assign_strengths(spec, M, world.report.warnings);
      s[k] = first_peak_stress(M).first;
    }
    const double mean = std::accumulate(s.begin(), s.end(), 0.0) / n;
    double var = 0;
    for (double v : s) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / (n - 1));
    std::sort(s.begin(), s.end());
    double ks = 0;
    for (int k = 0; k < n; ++k) ks = std::max({ks, std::abs(w.cdf(s[k]) - double(k) / n), std::abs(w.cdf(s[k]) - double(k + 1) / n)});
    std::printf("mesh %.4g m: %zu joints; first peak over %d seeds: mean %.4g MPa (oracle %.4g), sd %.4g MPa (oracle %.4g), KS %.4f\n",
                mesh, J.size(), n, mean * 1e-6, w.mean * 1e-6, sd * 1e-6, w.sd * 1e-6, ks);
    EXPECT_NEAR(mean, w.mean, 4 * w.sd / std::sqrt(n)) << "mesh " << mesh;
    EXPECT_NEAR(sd, w.sd, 4 * w.sd / std::sqrt(2.0 * n)) << "mesh " << mesh;
    EXPECT_LT(ks, 1.63 / std::sqrt(n)) << "mesh " << mesh;
    means.push_back(mean);
  }
  EXPECT_NEAR(means[0], means[1], 4 * std::sqrt(2.0) * w.sd / std::sqrt(n));
}

// "volume": the area shares of a body sum to its area, and each joint's draw is Weibull at its
// own scale: (f / (sigma_0 (S_ref / s)^(1/m)))^m is exponential with mean 1 (within 5 standard
// errors over every joint of 40 seeds).
TEST(Strength, VolumeSharesSumToTheAreaAndDrawAtTheirScale) {
  SceneSpec spec = load_scene_text(bar_scene(0.001, 0.02, 1e-6, 1, "volume"), "bar.toml");
  World world = build_world(spec);
  Model& M = world.model;
  const auto& J = M.joints;
  double area = 0, sum = 0;
  std::size_t count = 0;
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) area += J.flaw_share[j];
  EXPECT_NEAR(area, kL * kH, 1e-12 * kL * kH);
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    spec.materials[0].fracture.strength.seed = seed;
    assign_strengths(spec, M, world.report.warnings);
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
      sum += std::pow(J.f_t[j] / (kScale * std::pow(kRef / J.flaw_share[j], 1 / kM)), kM);
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 1.0, 5.0 / std::sqrt(static_cast<double>(count)));
}

// The solver breaks the bar where its drawn strengths say. Pulled slowly (v = 0.03 m/s: the
// start's wave rho c v = 0.4 MPa, 1.2 % of the strength), the first joint past its peak is the
// one first_peak_stress names (or one within 0.5 % of its stress), at a nominal stress within
// 7 % of it: the wave, and the jointed mesh's own unevenness (a joint's compliance h / p is a
// tenth of its triangle's at p = 10 E, and differs with its angle; 5.7 % the largest seen at
// v = 0.02 m/s, 5.4 % at this v: 27.63 against 29.21 MPa, 1 mm, seed 4). Over the seeds at
// both sizes the mean lies within 3 standard errors of the weakest-link mean.
TEST(Strength, BarUnderSlowTensionBreaksAtItsWeakestJoint) {
  const Weibull w = bar_oracle();
  const int seeds = 4;
  const double v = 0.03;
  for (double mesh : {0.002, 0.001}) {
    double mean = 0;
    for (int k = 1; k <= seeds; ++k) {
      World world = testing::world_from(bar_scene(mesh, v, 1.0, static_cast<uint64_t>(k)));
      const Model& M = world.model;
      const auto [predicted, weakest] = first_peak_stress(M);
      const uint64_t steps = static_cast<uint64_t>(1.3 * predicted / (70e9 * v / kL) / M.dt);
      double at_peak = -1;
      int64_t first = -1;
      for (uint64_t done = 0; done < steps && first < 0; done += 1000)
        testing::advance(world, 1000, 2, 10, [&](const World& wd, double) {
          if (first >= 0) return;
          const auto& JS = wd.state.joints;
          for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
            if (JS.dmax0[j] > 0 || JS.dmax1[j] > 0 || JS.dmax2[j] > 0) {
              first = j;
              at_peak = wd.state.sensor_values[0];
              break;
            }
        });
      ASSERT_GE(first, 0) << "no joint reached its peak by 1.3 times the predicted stress";
      const auto& J = M.joints;
      const uint32_t j = static_cast<uint32_t>(first);
      const double ux = M.nodes.x0[J.i1[j]] - M.nodes.x0[J.i0[j]], uy = M.nodes.y0[J.i1[j]] - M.nodes.y0[J.i0[j]];
      const double nx = std::abs(uy) / std::hypot(ux, uy), ny = std::abs(ux) / std::hypot(ux, uy);
      const double first_pred = std::min(J.f_t[j] / (nx * nx), J.f_s[j] / (nx * ny));
      std::printf("mesh %.4g seed %d: predicted %.4g MPa at joint %u, first past its peak %u (its %.4g MPa) at %.4g MPa\n",
                  mesh, k, predicted * 1e-6, weakest, j, first_pred * 1e-6, at_peak * 1e-6);
      EXPECT_LE(first_pred, 1.005 * predicted);
      EXPECT_NEAR(at_peak, predicted, 0.07 * predicted);
      mean += at_peak / seeds;
    }
    EXPECT_NEAR(mean, w.mean, 3 * w.sd / std::sqrt(double(seeds))) << "mesh " << mesh;
  }
}

TEST(Strength, SameSeedSameBitsOnOneAndTwoThreads) {
  const std::string scene = bar_scene(0.001, 2.0, 1.0, 3);
  World a = testing::world_from(scene), b = testing::world_from(scene), c = testing::world_from(bar_scene(0.001, 2.0, 1.0, 4));
  EXPECT_EQ(a.model.joints.f_t, b.model.joints.f_t);
  EXPECT_NE(a.model.joints.f_t, c.model.joints.f_t);
  testing::advance(a, 3000, 1, 100);
  testing::advance(b, 3000, 2, 100);
  EXPECT_TRUE(testing::differing_columns(a.state, b.state).empty());
  EXPECT_GT(a.state.events.broken, 0u) << "the bar should break within 3000 steps at 2 m/s";
}

TEST(Strength, BadKeysNameTheLineAndTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      load_scene_text(text, "bar.toml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string text = bar_scene(0.002, 0.02, 1e-6, 1);
  std::string typo = text;
  typo.replace(typo.find("modulus"), 7, "modulos");
  const std::string e1 = error_of(typo);
  EXPECT_NE(e1.find("bar.toml:22:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("materials.glass.fracture.strength.modulos: unknown key; did you mean modulus?"), std::string::npos) << e1;
  std::string neg = text;
  neg.replace(neg.find("seed = 1"), 8, "seed = -2");
  const std::string e2 = error_of(neg);
  EXPECT_NE(e2.find("bar.toml:26:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("materials.glass.fracture.strength.seed: must be a whole number"), std::string::npos) << e2;
}

}  // namespace
}  // namespace shatter
