// accuracy-cost: what accuracy costs in time, on the laminated glass beam.
//   accuracy-cost [--makeup M] [--sizes S1,S2,...] [--safety F1,F2,...] [--end-time T]
//                 [--threads N] [--out-dir DIR] [--doc FILE] [--no-effects]
// Sweeps the fine-zone mesh size and the time-step safety factor on a shortened beam, and
// measures against the finest, smallest-step run: the first P arrival at RF1 and RF3, the
// peak impact force, the first break of the top ply, the broken-joint count, the energy
// balance error, and the wall time. Then what each optional effect costs and changes, against
// the base run (the second-finest size at the default safety): damping off, friction off, a
// perfect bond instead of the interface law (strengths and energies x 1000), the contact
// refresh buffer doubled. Writes a table (markdown) and a plot of error against seconds with
// its Pareto front (tools/plot_accuracy_cost.py).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/common/run_scene.h"
#include "apps/lg-impact/analysis.h"
#include "engine/setup/scene.h"

using namespace shatter;
namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  double size = 0, safety = 0;
  std::vector<std::string> sets;
};

struct Outcome {
  Case c;
  lg::BeamReport r;
  double wall = 0;
  uint64_t steps = 0;
  std::size_t triangles = 0;
};

std::vector<double> list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
  return v;
}

double rel(double a, double ref) { return std::isfinite(a) && std::isfinite(ref) && ref != 0 ? std::abs(a / ref - 1) : NAN; }

std::string pct(double v) { return std::isfinite(v) ? fmt::format("{:.2f} %", 100 * v) : "n/a"; }

// The optional effects against the base run (the given size, the scene's own safety): each
// switched off or changed in turn.
std::vector<Case> effect_cases(const SceneSpec& spec, double base_size, const std::vector<std::string>& base_sets) {
  std::vector<Case> effects;
  Case base{"base", base_size, spec.safety, base_sets};
  effects.push_back(base);
  Case damp = base;
  damp.name = "damping off";
  for (const auto& m : spec.materials) damp.sets.push_back("materials." + m.name + ".damping=0.0");
  effects.push_back(damp);
  Case fric = base;
  fric.name = "friction off";
  for (std::size_t i = 0; i < spec.contact.pairs.size(); ++i) fric.sets.push_back(fmt::format("contact.pairs.{}.friction=0.0", i));
  effects.push_back(fric);
  Case bond = base;
  bond.name = "perfect bond";
  for (std::size_t i = 0; i < spec.interfaces.size(); ++i)
    for (const char* k : {"normal_strength", "shear_strength", "g1c", "g2c"}) {
      const auto& is = spec.interfaces[i];
      const double v = k[0] == 'n' ? is.normal_strength : k[0] == 's' ? is.shear_strength : k[1] == '1' ? is.g1c : is.g2c;
      bond.sets.push_back(fmt::format("interfaces.{}.{}={:.17g}", i, k, 1000 * v));
    }
  effects.push_back(bond);
  Case buf = base;
  buf.name = "contact buffer x2";
  buf.sets.push_back("contact.buffer=" + fmt::format("{:.17g}", base_size));  // default: half the smallest element
  effects.push_back(buf);
  return effects;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"accuracy-cost: accuracy against time on the laminated glass beam"};
  std::string makeup = "ANG-FTG", sizes = "2e-3,1e-3,5e-4,2.5e-4", safeties = "0.9,0.5,0.25";
  std::string out_dir = "results/accuracy-cost", doc = "docs/results/accuracy-cost.md";
  double end_time = 5e-4;
  int threads = 1;
  bool no_effects = false;
  app.add_option("--makeup", makeup, "beam make-up (scenes/lg-beam/<MAKEUP>.toml)");
  app.add_option("--sizes", sizes, "fine-zone sizes, m, comma-separated (finest is the reference)");
  app.add_option("--safety", safeties, "time-step safety factors, comma-separated (smallest is the reference)");
  app.add_option("--end-time", end_time, "end time of every run, s")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
  app.add_option("--out-dir", out_dir, "results of the runs");
  app.add_option("--doc", doc, "the table (markdown); the plot goes beside it");
  app.add_flag("--no-effects", no_effects, "skip the optional effects");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const std::string scene = std::string(SHATTER_SOURCE_DIR) + "/scenes/lg-beam/" + makeup + ".toml";
    const SceneSpec spec = load_scene_file(scene);
    auto size_sets = [&](double size) {
      std::vector<std::string> s;
      for (const auto& b : spec.bodies)
        for (std::size_t i = 0; i < b.refine.size(); ++i) s.push_back(fmt::format("bodies.{}.refine.{}.size={:.17g}", b.name, i, size));
      return s;
    };
    std::vector<double> S = list(sizes), F = list(safeties);
    std::sort(S.begin(), S.end());
    std::sort(F.begin(), F.end());
    std::vector<Case> cases;
    for (double s : S)
      for (double f : F) {
        Case c{fmt::format("h{:.3g}mm-s{:.2g}", s * 1e3, f), s, f, size_sets(s)};
        c.sets.push_back(fmt::format("time.safety={:.17g}", f));
        cases.push_back(c);
      }
    // Effects against the base: the second-finest size, the scene's own safety.
    const double base_size = S.size() > 1 ? S[1] : S[0];
    std::vector<Case> effects;
    if (!no_effects) effects = effect_cases(spec, base_size, size_sets(base_size));
    std::vector<lg::PointSpec> points;
    for (const auto& s : spec.sensors) points.push_back({s.name, s.point[0], s.point[1]});
    fs::create_directories(out_dir);
    auto run = [&](const Case& c) {
      SceneRun rq;
      rq.scene = scene;
      rq.sets = c.sets;
      rq.sets.push_back("output.frames_every=1.0");
      rq.out = (fs::path(out_dir) / (c.name + ".h5")).string();
      for (char& ch : rq.out)
        if (ch == ' ') ch = '_';
      rq.threads = threads;
      rq.end_time = end_time;
      rq.quiet = true;
      const SceneRunResult res = run_scene(rq);
      Outcome o{c, lg::analyse(res.result, makeup, points), res.run.wall_seconds, res.run.steps, res.triangles};
      std::fprintf(stderr, "accuracy-cost %s: %llu steps, %zu triangles, %.1f s\n", c.name.c_str(),
                   static_cast<unsigned long long>(o.steps), o.triangles, o.wall);
      return o;
    };
    std::vector<Outcome> sweep, eff;
    for (const auto& c : cases) sweep.push_back(run(c));
    for (const auto& c : effects) eff.push_back(run(c));

    auto metrics = [](const lg::BeamReport& r) {
      const double t0 = r.contact.first;
      return std::vector<double>{r.points.size() > 0 ? r.points[0].arrival_acceleration - t0 : NAN,
                                 r.points.size() > 2 ? r.points[2].arrival_acceleration - t0 : NAN, r.contact.peak,
                                 r.first_break.empty() ? NAN : r.first_break[0] - t0,
                                 static_cast<double>(r.broken_joints)};
    };
    const Outcome& ref = sweep.front();  // finest size, smallest safety
    const auto m_ref = metrics(ref.r);
    std::ofstream md(doc);
    md << "# What accuracy costs in time\n\n"
       << fmt::format("Generated by `accuracy-cost --makeup {} --sizes {} --safety {} --end-time {:g} --threads {}` "
                      "(scenes/lg-beam/{}.toml shortened to {:g} ms). Errors are relative to the finest, smallest-step "
                      "run ({}); times from first contact. The error column of the plot is the largest of the five "
                      "relative errors.\n\n",
                      makeup, sizes, safeties, end_time, threads, makeup, end_time * 1e3, ref.c.name)
       << "| run | fine (mm) | safety | triangles | steps | wall (s) | RF1 arrival | RF3 arrival | peak force | top "
          "first break | broken joints | balance error | largest error |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ofstream csv(fs::path(doc).replace_extension(".csv"));
    csv << "run,wall_s,largest_error\n";
    for (const auto& o : sweep) {
      const auto m = metrics(o.r);
      double worst = 0;
      std::string cells;
      for (std::size_t k = 0; k < m.size(); ++k) {
        const double e = rel(m[k], m_ref[k]);
        if (std::isfinite(e)) worst = std::max(worst, e);
        cells += " " + pct(e) + " |";
      }
      md << fmt::format("| {} | {:.3g} | {:.2g} | {} | {} | {:.1f} |{} {:.2g} % | {} |\n", o.c.name, o.c.size * 1e3,
                        o.c.safety, o.triangles, o.steps, o.wall, cells, 100 * o.r.balance_error_max, pct(worst));
      csv << fmt::format("{},{:.6g},{:.6g}\n", o.c.name, o.wall, worst);
    }
    if (!eff.empty()) {
      const auto m_base = metrics(eff.front().r);
      md << "\n## What each optional effect costs and changes (against the base run)\n\n"
         << "| effect | wall (s) | time vs base | RF1 arrival | RF3 arrival | peak force | top first break | broken "
            "joints | balance error |\n|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& o : eff) {
        const auto m = metrics(o.r);
        std::string cells;
        for (std::size_t k = 0; k < m.size(); ++k) cells += " " + pct(rel(m[k], m_base[k])) + " |";
        md << fmt::format("| {} | {:.1f} | {:.3f} |{} {:.2g} % |\n", o.c.name, o.wall, o.wall / eff.front().wall, cells,
                          100 * o.r.balance_error_max);
      }
    }
    md.close();
    csv.close();
    const std::string cmd = fmt::format("/usr/bin/python3 '{}/tools/plot_accuracy_cost.py' '{}' '{}'", SHATTER_SOURCE_DIR,
                                        fs::path(doc).replace_extension(".csv").string(),
                                        fs::path(doc).replace_extension(".png").string());
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "accuracy-cost: the plot failed (%s)\n", cmd.c_str());
    std::printf("table %s, plot %s\n", doc.c_str(), fs::path(doc).replace_extension(".png").c_str());
  } catch (const SceneError& e) {
    std::fprintf(stderr, "accuracy-cost: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy-cost: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
