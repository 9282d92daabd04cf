// The laminated glass beam, reduced to CI size: the ANG-FTG scene of scenes/lg-beam with a
// coarse mesh (4 mm everywhere) for 0.2 ms, run through the lg-impact app, then checked
// against the first P arrival, the breakage order, the energy balance, finiteness, the
// impactor staying out of the glass, and the report script running on the result.
#include <gtest/gtest.h>
#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/lg-impact/analysis.h"
#include "engine/io/hdf5_file.h"
#include "tests/builders.h"

namespace shatter {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Distance from p to the nearest edge of triangle (a, b, c) when p is inside it, else -1.
double depth_inside(const double* p, const double* a, const double* b, const double* c) {
  auto side = [&](const double* u, const double* v) {
    const double ex = v[0] - u[0], ey = v[1] - u[1];
    return (ex * (p[1] - u[1]) - ey * (p[0] - u[0])) / std::hypot(ex, ey);
  };
  double d0 = side(a, b), d1 = side(b, c), d2 = side(c, a);
  if (d0 < 0 && d1 < 0 && d2 < 0) d0 = -d0, d1 = -d1, d2 = -d2;  // clockwise
  if (d0 <= 0 || d1 <= 0 || d2 <= 0) return -1;
  return std::min({d0, d1, d2});
}

// One run serves every check (ctest runs each TEST in its own process).
struct ReducedBeam {
  std::string dir_, result_;
  int status_ = -1;
  lg::BeamReport report_;
  ReducedBeam() {
    dir_ = testing::temp_path("lg-beam");
    fs::remove_all(dir_);
    const std::string sets =
        " --set bodies.top.mesh_size=0.004 --set bodies.bottom.mesh_size=0.004 --set bodies.pvb.mesh_size=0.004"
        // The P-front oracle is for an elastic medium: the seed's damping (beta = 1) makes the
        // glass Kelvin-Voigt, whose short waves outrun c_P (the full runs keep it).
        " --set materials.ang.damping=0 --set materials.ftg.damping=0 --set output.frames_every=2e-5";
    const std::string cmd = std::string(LG_IMPACT_BINARY) + " ANG-FTG --fine 0.004 --end-time 2e-4 --threads 2" +
                            " --quiet --pictures 1e-4,2e-4 --out-dir " + dir_ + sets;
    status_ = std::system(cmd.c_str());
    result_ = dir_ + "/ANG-FTG.h5";
    if (status_ == 0)
      report_ = lg::analyse(result_, "ANG-FTG", {{"RF1", 0.076, 0.0}, {"RF2", 0.25, 0.0}, {"RF3", 0.46, 0.0}});
  }
};

void RunsAndWritesTheSummary(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  EXPECT_TRUE(fs::exists(dir_ + "/ANG-FTG/summary.json"));
  EXPECT_TRUE(fs::exists(dir_ + "/ANG-FTG/force.csv"));
  for (const char* png : {"force.png", "reference.png", "energy.png"}) EXPECT_TRUE(fs::exists(dir_ + "/ANG-FTG/" + png)) << png;
  EXPECT_NE(read_text(dir_ + "/ANG-FTG/summary.json").find("\"wave_speeds\""), std::string::npos);
}

void FirstPArrivalAtRf1(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  // Jointed-mesh estimate: the derived effective modulus of a 10E-penalty jointed mesh is
  // 0.84 E (validation.md section 1), so c = c_P(plane stress) sqrt(0.84); the path is the
  // straight line from the impact point (x = 0, top face) to RF1 (x = 76 mm, bottom face).
  // At this mesh the 1.52 mm PVB is one element thick, which couples the plies at once (the
  // continuum's d/c_P(PVB) delay needs several elements through the layer).
  const double c_p = std::sqrt(70e9 / (2500.0 * (1 - 0.2 * 0.2)));
  const double c_j = c_p * std::sqrt(0.84);
  const double path = std::hypot(0.076, 0.01752);
  const double expected = path / c_j;
  const double measured = report_.points[0].arrival_acceleration - report_.contact.first;
  std::printf("RF1 first arrival %.4g us after contact, estimate %.4g us (ratio %.4f)\n", measured * 1e6,
              expected * 1e6, measured / expected);
  EXPECT_NEAR(measured / expected, 1.0, 0.15);  // the bound
}

void TopPlyCracksFirst(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  const double top = report_.first_break[0], bottom = report_.first_break[2];
  ASSERT_EQ(report_.bodies[0], "top");
  ASSERT_EQ(report_.bodies[2], "bottom");
  std::printf("first break: top %.4g ms, bottom %.4g ms\n", top * 1e3, bottom * 1e3);
  ASSERT_TRUE(std::isfinite(top));
  EXPECT_TRUE(std::isnan(bottom) || top < bottom);
}

void EnergyBalancesAndEverythingIsFinite(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  std::printf("balance error %.3g of the input %.4g J/m\n", report_.balance_error_max, report_.input_energy);
  EXPECT_LT(report_.balance_error_max, 0.02);  // the bound
  EXPECT_TRUE(report_.finite);
  EXPECT_GT(report_.contact.peak, 0);
}

void ImpactorNeverPassesThroughTheGlass(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  const H5File f = H5File::open_read(result_);
  const auto tri = f.read_doubles("/mesh/triangles");
  const auto tbody = f.read_doubles("/mesh/triangle_body");
  const auto nbody = f.read_doubles("/mesh/node_body");
  // Bodies: 0 top, 2 bottom (glass), 3 impactor.
  double deepest = 0;
  std::size_t frames = 0;
  for (std::size_t k = 0;; ++k) {
    char g[64];
    std::snprintf(g, sizeof g, "/frames/%06zu/nodes/position", k);
    if (!f.exists(g)) break;
    ++frames;
    const auto x = f.read_doubles(g);
    for (std::size_t n = 0; n < nbody.size(); ++n) {
      if (nbody[n] != 3 || x[2 * n + 1] > 0.0176 + 0.002) continue;
      for (std::size_t t = 0; t < tbody.size(); ++t) {
        if (tbody[t] != 0 && tbody[t] != 2) continue;
        const auto* a = &x[2 * static_cast<std::size_t>(tri[3 * t])];
        const auto* b = &x[2 * static_cast<std::size_t>(tri[3 * t + 1])];
        const auto* c = &x[2 * static_cast<std::size_t>(tri[3 * t + 2])];
        deepest = std::max(deepest, depth_inside(&x[2 * n], a, b, c));
      }
    }
  }
  std::printf("%zu frames, deepest impactor node inside the glass: %.3g mm\n", frames, deepest * 1e3);
  EXPECT_GE(frames, 10u);
  // Penalty contact lets surfaces overlap a little; passing through would put a node deep
  // inside a glass triangle. Bound: a tenth of the 4 mm element size.
  EXPECT_LT(deepest, 4e-4);
}

void ReportScriptRunsOnTheResult(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  const std::string out = dir_ + "/docs";
  const std::string cmd = "/usr/bin/python3 " + std::string(SHATTER_SOURCE_DIR) + "/tools/lg_report.py " + dir_ +
                          " --out " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string rep = read_text(out + "/ANG-FTG/report.md");
  EXPECT_NE(rep.find("| peak impact force (kN/m) |"), std::string::npos);
  // The largest force over every step, as the run's own analysis has it (4 digits, kN/m).
  EXPECT_NE(rep.find("| largest impact force over every step (kN/m) | " +
                     fmt::format("{:.4g}", report_.contact.largest * 1e-3) + " in the sample interval ending "),
            std::string::npos);
  EXPECT_NE(rep.find("## Where we disagree with the seed"), std::string::npos);
  EXPECT_NE(read_text(out + "/summary.md").find("[ANG-FTG](ANG-FTG/report.md)"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/ANG-FTG/force.png"));
}

// lg-impact --members N --analyse-only writes beam.csv from the members done so far: the beam's
// result as member 1 of an ensemble (status "done"), member 2 not run. Oracle: member 1's row
// has the single result's own analysis (its top ply's first break and its largest force, to the
// 6 digits beam.csv writes); member 2 is listed as not run; and the same tables once member 1's result is gone.
void EnsembleAnalysisOfTheMembersDone(const ReducedBeam& b) {
  const auto& [dir_, result_, status_, report_] = b;
  ASSERT_EQ(status_, 0);
  const fs::path ens = fs::path(dir_) / "ens" / "ANG-FTG-ensemble";
  fs::create_directories(ens);
  fs::copy_file(result_, ens / "member-0001.h5");
  std::ofstream(ens / "member-0001.status") << "done 1.0\n";
  const std::string cmd = std::string(LG_IMPACT_BINARY) + " ANG-FTG --members 2 --analyse-only --fine 0.004 --quiet" +
                          " --out-dir " + (fs::path(dir_) / "ens").string() + " 2> /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::istringstream csv(read_text((ens / "beam.csv").string()));
  std::string header, one, two;
  std::getline(csv, header);
  std::getline(csv, one);
  std::getline(csv, two);
  double top = NAN;
  for (std::size_t i = 0; i < report_.bodies.size(); ++i)
    if (report_.bodies[i] == "top") top = report_.first_break[i];
  ASSERT_TRUE(std::isfinite(top)) << "the reduced beam's top ply did not break";
  EXPECT_EQ(one.rfind("1,1,done,top," + fmt::format("{:.6g}", top * 1e3) + ",", 0), 0u) << one;
  EXPECT_EQ(two.rfind("2,2,not run,", 0), 0u) << two;
  // Its last column, the largest force over every step, is the result's own (kN/m, 6 digits),
  // and no lower than the largest sample (the peak_force column).
  ASSERT_GT(report_.contact.largest, 0.0);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "largest_force_kN_per_m");
  EXPECT_EQ(one.substr(one.rfind(',') + 1), fmt::format("{:.6g}", report_.contact.largest * 1e-3)) << one;
  EXPECT_GE(report_.contact.largest, report_.contact.peak);
  // Its result deleted, member 1 keeps its row from its kept values (member-0001.beam), and
  // beam.csv and beam.json come out as they were with the result there.
  const std::string csv_before = read_text((ens / "beam.csv").string()), js_before = read_text((ens / "beam.json").string());
  ASSERT_TRUE(fs::exists(ens / "member-0001.beam"));
  fs::remove(ens / "member-0001.h5");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_text((ens / "beam.csv").string()), csv_before);
  EXPECT_EQ(read_text((ens / "beam.json").string()), js_before);
}

TEST(LgBeam, ReducedBeamAgainstItsOracles) {
  const ReducedBeam b;
  ASSERT_EQ(b.status_, 0);
  {
    SCOPED_TRACE("RunsAndWritesTheSummary");
    RunsAndWritesTheSummary(b);
  }
  {
    SCOPED_TRACE("FirstPArrivalAtRf1");
    FirstPArrivalAtRf1(b);
  }
  {
    SCOPED_TRACE("TopPlyCracksFirst");
    TopPlyCracksFirst(b);
  }
  {
    SCOPED_TRACE("EnergyBalancesAndEverythingIsFinite");
    EnergyBalancesAndEverythingIsFinite(b);
  }
  {
    SCOPED_TRACE("ImpactorNeverPassesThroughTheGlass");
    ImpactorNeverPassesThroughTheGlass(b);
  }
  {
    SCOPED_TRACE("ReportScriptRunsOnTheResult");
    ReportScriptRunsOnTheResult(b);
  }
  {
    SCOPED_TRACE("EnsembleAnalysisOfTheMembersDone");
    EnsembleAnalysisOfTheMembersDone(b);
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(b.dir_);
}

}  // namespace
}  // namespace shatter

namespace shatter {
namespace {
// lg-impact --resume continues a finished make-up to a later end with nothing but the new
// --end-time: the checkpoint holds the first run's --fine and --set. The continued result
// holds the series and frames of the run made to that end at once, bit for bit.
TEST(LgBeam, ResumeContinuesAFinishedRunToALaterEnd) {
  const std::string dir = testing::temp_path("lg-resume"), whole = dir + "/whole", part = dir + "/part";
  fs::remove_all(dir);
  const std::string sets =
      " --fine 0.004 --set bodies.top.mesh_size=0.004 --set bodies.bottom.mesh_size=0.004"
      " --set bodies.pvb.mesh_size=0.004 --set output.frames_every=2e-5 --threads 2 --quiet --no-pictures";
  const std::string app = std::string(LG_IMPACT_BINARY) + " ANG-FTG";
  ASSERT_EQ(std::system((app + sets + " --end-time 1e-4 --out-dir " + whole).c_str()), 0);
  ASSERT_EQ(std::system((app + sets + " --end-time 5e-5 --checkpoint-every 1 --out-dir " + part).c_str()), 0);
  ASSERT_TRUE(fs::exists(part + "/ANG-FTG.checkpoint.h5"));
  ASSERT_EQ(std::system((app + " --resume --end-time 1e-4 --quiet --no-pictures --out-dir " + part).c_str()), 0);
  H5File fa = H5File::open_read(whole + "/ANG-FTG.h5"), fb = H5File::open_read(part + "/ANG-FTG.h5");
  const auto names = list_datasets(fa);
  ASSERT_EQ(names, list_datasets(fb));
  for (const auto& d : names)
    if (d.rfind("/meta", 0) != 0) EXPECT_TRUE(read_raw(fa, d) == read_raw(fb, d)) << "dataset " << d << " differs";
  EXPECT_GT(fb.read_doubles("/series/time").back(), 0.99e-4);
}
}  // namespace
}  // namespace shatter

namespace shatter {
namespace {

// The value after `"key": ` at or after `from` in a JSON text (NaN if absent).
double json_after(const std::string& text, const std::string& key, std::size_t from = 0) {
  const std::size_t at = text.find("\"" + key + "\": ", from);
  return at == std::string::npos ? std::nan("") : std::atof(text.c_str() + at + key.size() + 4);
}

}  // namespace

// lg-impact --undamped-speeds runs the beam again without the glass's damping (2 mm, 0.12 ms)
// and writes its P-front speeds beside the damped ones. Oracles: the undamped RF1-RF2 speed
// lies within 15 % of the jointed-mesh P speed c_P sqrt(0.84) (the bound of FirstPArrivalAtRf1:
// the raised joints are stiffer, so it lies between that and c_P), and the damped pick runs
// ahead of it (a Kelvin-Voigt medium's short waves outrun c_P).
TEST(LgBeam, UndampedSpeedsBesideTheDampedPrecursor) {
  const std::string dir = testing::temp_path("lg-undamped");
  fs::remove_all(dir);
  const std::string cmd = std::string(LG_IMPACT_BINARY) + " FTG-ANG --fine 0.004 --end-time 1.2e-4 --threads 2" +
                          " --quiet --no-pictures --undamped-speeds --out-dir " + dir;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string js = read_text(dir + "/FTG-ANG/summary.json");
  const std::size_t und = js.find("\"wave_speeds_undamped\"");
  ASSERT_NE(und, std::string::npos) << js;
  const double undamped = json_after(js, "from_acceleration", und);
  const double damped = json_after(js, "from_acceleration", js.find("\"wave_speeds\""));
  const double c_j = std::sqrt(70e9 / (2500.0 * (1 - 0.2 * 0.2))) * std::sqrt(0.84);
  std::printf("RF1-RF2: damped pick %.0f m/s, undamped %.0f m/s, jointed-mesh P speed %.0f m/s\n", damped, undamped, c_j);
  EXPECT_NEAR(undamped / c_j, 1.0, 0.15);
  EXPECT_GT(damped, undamped);
  EXPECT_EQ(json_after(js, "fine_size", und), 0.002);
}

}  // namespace shatter
