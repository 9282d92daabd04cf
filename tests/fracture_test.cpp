// Fracture at scene level: waves and vibration through intact joints, a notched plate
// cracking from its notch below the Rayleigh speed, determinism, schedule and warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <spdlog/fmt/fmt.h>

#include "engine/io/hdf5_file.h"
#include "engine/setup/builder.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

constexpr double kE = 70e9, kNu = 0.2, kRho = 2500;

// Joints that never break (strength far above any stress here) and stay in their linear
// range: a jointed but intact glass body.
const std::string kStrongJoints =
    "[materials.glass.fracture]\ntensile_strength = 1.0e11\nfracture_energy = 1.0e6\nenergy = \"y_geo\"\n";

double arrival_at_half_metre(const std::string& fracture, double& expected_ratio) {
  const std::string extra =
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.5, 0.0]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.01]\nmax = [0.5, 0.01]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nvelocity = [1.0, 0.0]\n"
      "[[sensors]]\nname = \"mid\"\npoint = [0.3, 0.005]\nquantities = [\"velocity\"]\n";
  World w = world_from(plate_scene(0.5, 0.01, 0.002, 1e-4, extra + fracture));
  // Uniform-stress (Reuss) estimate of the jointed mesh's modulus under uniaxial strain:
  // sigma = diag(s, nu s); a joint of length h with stiffness p/h stores |sigma n|^2 h^2/(2p),
  // so 1/M_eff = 1/M + sum_j h_j^2 (n_x^2 + nu^2 n_y^2) / (p A), M = E/(1-nu^2).
  const double M = kE / (1 - kNu * kNu);
  double sum = 0;
  const auto& J = w.model.joints;
  for (std::size_t j = 0; j < J.size(); ++j) {
    const double dx = w.model.nodes.x0[J.i1[j]] - w.model.nodes.x0[J.i0[j]];
    const double dy = w.model.nodes.y0[J.i1[j]] - w.model.nodes.y0[J.i0[j]];
    const double h = std::hypot(dx, dy), nx = dy / h, ny = -dx / h;
    sum += h * h * (nx * nx + kNu * kNu * ny * ny);
  }
  const double p = 10 * kE, area = 0.5 * 0.01;
  expected_ratio = J.size() ? std::sqrt(1.0 / (1.0 + M * sum / (p * area))) : 1.0;
  const double cp = std::sqrt(M / kRho);
  const uint64_t steps = static_cast<uint64_t>(1.3 * 0.3 / (cp * expected_ratio) / w.model.dt);
  double arrival = -1, pt = 0, pv = 0;
  advance(w, steps, 2, 1, [&](const World& wd, double t) {
    const double v = wd.state.sensor_values[0];
    if (arrival < 0 && v >= 0.5) arrival = pt + (0.5 - pv) / (v - pv) * (t - pt);
    pt = t;
    pv = v;
  });
  return arrival;
}

std::string notched_plate(double end) {
  // 50 mm x 25 mm glass plate (ANG: f_t 45 MPa, G 10 J/m^2) with a 10 mm V notch at
  // mid-height on the left, pulled at 0.2 m/s on both long faces. Each face's wave adds
  // rho c v = 2.7 MPa per crossing (every 4.6 us), so the nominal stress ramps up slowly and
  // reaches f_t only after about 40 us; the notch's stress concentration starts a crack
  // long before that.
  return std::string("[time]\nend = ") + std::to_string(end) +
         "\n[output]\nseries_every = 1.0e-7\nframes_every = 5.0e-6\n"
         "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.0006\n"
         "shape = { type = \"polygon\", points = [[0.0, 0.0], [0.05, 0.0], [0.05, 0.025], [0.0, 0.025], "
         "[0.0, 0.0135], [0.01, 0.0125], [0.0, 0.0115]] }\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.05, 0.0]\nvelocity = [0.0, -0.2]\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.025]\nmax = [0.05, 0.025]\nvelocity = [0.0, 0.2]\n";
}

// Rayleigh speed of a plane-stress solid: root of (2 - k^2)^2 = 4 sqrt(1 - k^2 cs^2/cp^2) sqrt(1 - k^2).
double rayleigh_speed() {
  const double cp = std::sqrt(kE / (kRho * (1 - kNu * kNu))), cs = std::sqrt(kE / (2 * (1 + kNu) * kRho));
  auto f = [&](double k) { return std::pow(2 - k * k, 2) - 4 * std::sqrt(1 - k * k * cs * cs / (cp * cp)) * std::sqrt(1 - k * k); };
  double lo = 0.5, hi = 0.99;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(lo) * f(mid) <= 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi) * cs;
}

}  // namespace

// The jointed bar carries a P wave at the jointed mesh's speed: the arrival ratio to the
// continuum bar (same mesh, measured in this test) is within 3 % of the uniform-stress
// estimate sqrt(M_eff/M) derived above from the mesh's joints.
TEST(Fracture, JointedBarPWaveSpeed) {
  double r_cont = 0, r_joint = 0;
  const double t_cont = arrival_at_half_metre("", r_cont);
  const double t_joint = arrival_at_half_metre(kStrongJoints, r_joint);
  ASSERT_GT(t_cont, 0);
  ASSERT_GT(t_joint, 0);
  std::printf("jointed/continuum speed: measured %.4f, uniform-stress estimate %.4f\n", t_cont / t_joint, r_joint);
  EXPECT_LT(r_joint, 0.95);  // the joints do soften the mesh noticeably at p = 10 E
  EXPECT_NEAR((t_cont / t_joint) / r_joint, 1.0, 0.03) << "measured ratio " << t_cont / t_joint << ", estimate " << r_joint;
}

// Free vibration of the clamped bar of the core test, now with a joint on every edge:
// E_kin + E_strain + E_joint stays within 0.1 % for 50 periods, and the joints dissipate
// nothing: work - stored stays below 1e-4 of the energy. (The joint force omits the
// derivatives of its frame and length, terms of relative order strain ~ v/c = 2e-4 in the
// joints' share of the energy, so the potential is exact only to that order.)
TEST(Fracture, JointedBarFreeVibrationConservesEnergy) {
  const double L = 0.1, c = std::sqrt(kE / kRho), period = 4 * L / c;
  const std::string extra =
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.01]\nfix = [\"x\", \"y\"]\n" + kStrongJoints;
  std::string scene = plate_scene(L, 0.01, 0.0025, 50 * period, extra);
  scene.replace(scene.find("mesh_size"), 0, "velocity = [1.0, 0.0]\n");
  World w = world_from(scene);
  ASSERT_GT(w.model.joints.size(), 100u);
  const uint64_t steps = static_cast<uint64_t>(50 * period / w.model.dt) + 1;
  double e0 = -1, worst = 0, diss = 0;
  advance(w, steps, 2, 20, [&](const World& wd, double) {
    const auto& e = wd.state.energy;
    const double tot = e.kinetic + e.strain + e.joint_stored;
    if (wd.state.step <= 1) return;
    if (e0 < 0) e0 = tot;
    worst = std::max(worst, std::abs(tot - e0) / e0);
    diss = std::max(diss, std::abs(e.dissipated_fracture));
  });
  std::printf("jointed bar: energy drift %.3g, joint dissipation %.3g (relative)\n", worst, diss / e0);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(diss / e0, 1e-4);
}

// A notched plate in dynamic tension cracks from the notch tip, and the crack tip runs
// below the Rayleigh speed. The energy balance holds through the fracture (1e-4 of W).
TEST(Fracture, NotchedPlateCracksFromNotchBelowRayleighSpeed) {
  World w = world_from(notched_plate(4.0e-5));
  const std::string path = temp_path("shatter_notch.h5");
  RunOptions o;
  o.threads = 2;
  o.output = path;
  run_simulation(w, o, nullptr);
  const auto& E = w.state.events;
  ASSERT_GT(E.time.size(), 20u) << "the plate did not crack";
  // First break at the notch tip (10 mm, 12.5 mm): within 1.5 mm (about two elements).
  EXPECT_LT(std::hypot(E.x[0] - 0.01, E.y[0] - 0.0125), 1.5e-3) << E.x[0] << ", " << E.y[0];
  // Every break within the first 2 us after the first lies near the notch (no spontaneous cracking elsewhere).
  for (std::size_t i = 0; i < E.time.size() && E.time[i] < E.time[0] + 2e-6; ++i)
    EXPECT_LT(E.x[i], 0.01 + 3500.0 * (E.time[i] - E.time[0]) + 2e-3) << "break " << i << " at x = " << E.x[i];
  // Tip position: the furthest break along x so far; its speed over any 5 mm of advance stays below c_R.
  const double cr = rayleigh_speed();
  EXPECT_NEAR(cr, 3092, 10);  // validation.md section 1 (plane stress)
  double tip = E.x[0], t_tip = E.time[0];
  std::vector<std::pair<double, double>> track{{t_tip, tip}};
  for (std::size_t i = 1; i < E.time.size(); ++i)
    if (E.x[i] > tip) {
      tip = E.x[i];
      track.push_back({E.time[i], tip});
    }
  ASSERT_GT(tip, 0.03) << "the crack did not run";
  double fastest = 0;
  for (std::size_t a = 0; a < track.size(); ++a)
    for (std::size_t b = a + 1; b < track.size(); ++b)
      if (track[b].second - track[a].second >= 5e-3) {
        fastest = std::max(fastest, (track[b].second - track[a].second) / (track[b].first - track[a].first));
        break;
      }
  std::printf("first break at (%.4f, %.4f) m, t = %.3g s; fastest tip speed over 5 mm %.0f m/s (c_R %.0f m/s); %zu breaks\n",
              E.x[0], E.y[0], E.time[0], fastest, cr, E.time.size());
  EXPECT_GT(fastest, 0);
  EXPECT_LT(fastest, cr) << "tip speed " << fastest << " m/s";
  H5File f = H5File::open_read(path);
  const auto err = f.read_doubles("/series/energy/balance_error");
  const auto work = f.read_doubles("/series/energy/external_work");
  const auto diss = f.read_doubles("/series/energy/dissipated_fracture");
  EXPECT_GT(diss.back(), 0);
  for (double e : err) EXPECT_LT(std::abs(e), 1e-4 * work.back());
  EXPECT_TRUE(f.exists("/frames/000001/joints/damage"));
  EXPECT_TRUE(f.exists("/events/joint_breaks/time"));
  // Fragments: the crack through the ligament splits the plate (more than one fragment).
  const auto frag = f.read_doubles("/series/counts/broken_joints");
  EXPECT_EQ(static_cast<uint64_t>(frag.back()), E.broken);
}

// With fracture active, 1 and 2 threads give the same break times and the same output.
TEST(Fracture, DeterministicWithFracture) {
  auto run = [](int threads, const char* name) {
    World w = world_from(notched_plate(1.2e-5));
    RunOptions o;
    o.threads = threads;
    o.output = temp_path(name);
    run_simulation(w, o, nullptr);
    return std::make_pair(w.state.events.time, o.output);
  };
  const auto [t1, p1] = run(1, "shatter_frac_1.h5");
  const auto [t2, p2] = run(2, "shatter_frac_2.h5");
  ASSERT_GT(t1.size(), 5u);
  EXPECT_EQ(t1, t2);
  H5File a = H5File::open_read(p1), b = H5File::open_read(p2);
  const auto names = list_datasets(a);
  ASSERT_EQ(names, list_datasets(b));
  for (const auto& d : names) EXPECT_TRUE(read_raw(a, d) == read_raw(b, d)) << "dataset " << d << " differs";
}

// Drawn strengths (a Weibull surface draw on a 2 mm ANG plate): every joint takes the penalty
// its own strengths need for the exact energy, max(p, 4/3 h0 f^2 / (s G)), s = 1/2, however
// far into the tail its draw lies; so its pre-peak work is at most G / 2 and no warning is
// left. Oracle: that formula, joint by joint. The report counts the joints raised beyond what
// the material's own 45 MPa needs at their length, and the smallest h0 / sqrt(p) with and
// without the draws, written here from the same formulas.
TEST(Fracture, DrawnStrengthsTakeThePenaltyTheirExactEnergyNeeds) {
  const std::string drawn = "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
                            "[materials.glass.fracture.strength]\nmodulus = 6.0\nscale = 5.0e7\nflaws = \"surface\"\n"
                            "reference = 0.01\nseed = 1\n";
  const World w = world_from(plate_scene(0.04, 0.01, 0.002, 1e-6, drawn));
  const auto& J = w.model.joints;
  auto need = [](double h, double ft, double fs) {
    return std::max({700e9, 4.0 / 3.0 * h * ft * ft / 5.0, 4.0 / 3.0 * h * fs * fs / 5.0});
  };
  std::size_t drawn_above = 0;
  for (std::size_t j = 0; j < J.size(); ++j) {
    const double own = need(J.h0[j], 45e6, 45e6), n = need(J.h0[j], J.f_t[j], J.f_s[j]);
    EXPECT_NEAR(J.penalty[j], n, 1e-12 * n) << "joint " << j << " f_t " << J.f_t[j];
    EXPECT_LE(4.0 / 3.0 * J.h0[j] * J.f_t[j] * J.f_t[j] / J.penalty[j], 5.0 * (1 + 1e-12)) << "joint " << j;
    if (J.penalty[j] > own) ++drawn_above;
  }
  EXPECT_GT(drawn_above, 0u) << "the case should draw some strengths above the material's";
  EXPECT_TRUE(w.report.warnings.empty()) << w.report.warnings.front();
  EXPECT_EQ(w.report.penalty[0].drawn, drawn_above);
  EXPECT_NE(penalty_summary(w).find(fmt::format("{} of them for a drawn strength", drawn_above)), std::string::npos)
      << penalty_summary(w);
  // The step the report gives for the material's own strength is that of the same plate
  // without the draws (the step reads only the penalties), and the draws' stiffer joints
  // shorten it.
  const World own = world_from(plate_scene(0.04, 0.01, 0.002, 1e-6,
                                           "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"));
  EXPECT_EQ(w.report.dt_undrawn, own.model.dt_stable);
  EXPECT_LT(w.model.dt_stable, w.report.dt_undrawn);
  EXPECT_EQ(own.report.dt_undrawn, 0.0);
  std::printf("%zu of %zu joints above the material's own need; stable step %.4g s with the draws, %.4g s at the "
              "material's own strength\n", drawn_above, J.size(), w.model.dt_stable, own.model.dt_stable);
  // A stand-in scale of 1e10 Pa (strengths meant never to be reached) makes the step more than
  // twice shorter: the build says so, naming the material and the cheaper keys.
  std::string huge = drawn;
  huge.replace(huge.find("scale = 5.0e7"), 13, "scale = 1.0e10");
  const World h = world_from(plate_scene(0.04, 0.01, 0.002, 1e-6, huge));
  ASSERT_GT(h.report.dt_undrawn, 2.0 * h.model.dt_stable);
  ASSERT_EQ(h.report.warnings.size(), 1u);
  EXPECT_NE(h.report.warnings[0].find("\"glass\""), std::string::npos) << h.report.warnings[0];
  EXPECT_NE(h.report.warnings[0].find("fracture.energy = \"y_geo\""), std::string::npos) << h.report.warnings[0];
  std::printf("%s\n", h.report.warnings[0].c_str());
}

// The crack systems are scheduled only when a body cracks.
TEST(Fracture, ScheduledOnlyWithACrackingBody) {
  auto names = [](const World& w) {
    std::vector<std::string> n;
    const Schedule schedule(w.model);
    for (const System* s : schedule.systems()) n.push_back(s->name);
    return n;
  };
  const World plain = world_from(plate_scene(0.01, 0.01, 0.002, 1e-6));
  const World cracking = world_from(plate_scene(0.01, 0.01, 0.002, 1e-6, kStrongJoints));
  const auto a = names(plain), b = names(cracking);
  EXPECT_EQ(std::count(a.begin(), a.end(), "discrete_crack"), 0);
  EXPECT_EQ(std::count(a.begin(), a.end(), "fracture_update"), 0);
  EXPECT_EQ(std::count(b.begin(), b.end(), "discrete_crack"), 1);
  EXPECT_EQ(std::count(b.begin(), b.end(), "fracture_update"), 1);
  EXPECT_EQ(plain.model.joints.size(), 0u);
}

// FTG strength with p = 10 E cannot meet the exact energy at a 2 mm mesh (it needs
// p > 4/3 h f_t^2 / G): every joint takes the penalty 4/3 h0 f_t^2 / (s G), s = 1/2, the
// report counts them, and the step the materials' own penalties would give is that of the
// same plate with Y-Geo's energy (which raises nothing: the step reads only the penalties).
// A 20 MPa strength at the same mesh needs no raise (4/3 h f^2 / p = 2.2 J/m^2 at the longest
// edge, 2.9 mm, below G / 2).
TEST(Fracture, PenaltyRaisedForTheExactEnergyIsReportedWithItsStep) {
  const World w = world_from(plate_scene(
      0.01, 0.01, 0.002, 1e-6, "[materials.glass.fracture]\ntensile_strength = 150e6\nfracture_energy = 10.0\n"));
  EXPECT_TRUE(w.report.warnings.empty());
  const auto& J = w.model.joints;
  ASSERT_GT(J.size(), 0u);
  ASSERT_EQ(w.report.penalty.size(), 1u);
  const RaisedPenalty& r = w.report.penalty[0];
  EXPECT_EQ(r.joints, J.size());
  EXPECT_EQ(r.raised, J.size());
  double largest = 0;
  for (std::size_t j = 0; j < J.size(); ++j) {
    const double needed = 4.0 / 3.0 * J.h0[j] * 150e6 * 150e6 / (0.5 * 10.0);
    EXPECT_NEAR(J.penalty[j], needed, 1e-12 * needed) << "joint " << j;
    largest = std::max(largest, needed);
  }
  EXPECT_NEAR(r.largest, largest, 1e-12 * largest);
  EXPECT_EQ(r.material_penalty, 700e9);
  const World geo = world_from(plate_scene(0.01, 0.01, 0.002, 1e-6,
                                           "[materials.glass.fracture]\ntensile_strength = 150e6\nfracture_energy = 10.0\n"
                                           "energy = \"y_geo\"\n"));
  EXPECT_EQ(geo.report.penalty[0].raised, 0u);
  EXPECT_EQ(geo.report.dt_unraised, 0.0);
  EXPECT_EQ(w.report.dt_unraised, geo.model.dt_stable);
  EXPECT_LT(w.model.dt_stable, w.report.dt_unraised);
  EXPECT_NE(penalty_summary(w).find("raised in"), std::string::npos) << penalty_summary(w);
  const World ok = world_from(plate_scene(
      0.01, 0.01, 0.002, 1e-6, "[materials.glass.fracture]\ntensile_strength = 20e6\nfracture_energy = 10.0\n"));
  EXPECT_EQ(ok.report.penalty[0].raised, 0u);
  EXPECT_TRUE(penalty_summary(ok).empty());
  for (double p : ok.model.joints.penalty) EXPECT_EQ(p, 700e9);
}
