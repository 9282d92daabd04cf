// accuracy-cost: what accuracy costs in time, on the laminated glass beam.
//   accuracy-cost [--makeup M] [--sizes S1,S2,...] [--safety F1,F2,...] [--mesh-seeds K]
//                 [--end-time T] [--threads N] [--set KEY=VALUE]... [--out-dir DIR] [--doc FILE]
//                 [--no-effects]
// Sweeps the fine-zone mesh size and the time-step safety factor on a shortened beam, and runs
// K randomised meshes (mesh_seed 0..K-1 on the glass and the PVB) at the second-finest size and
// the scene's safety. Against the finest, smallest-step run (the reference) it measures the
// questions the study asks (apps/accuracy-cost/floor.h): the first break of each ply and which
// breaks first, the peak force, the full peak (0.1 ms mean), the contact until the force drops
// to zero for good, the fragments of each ply, the broken joints, the first P arrival at RF1.
// The spread over the meshes is the error floor: an error below twice its sd is not resolved by
// one run. For each quantity the table names the cheapest configuration within the floor, with
// its minutes. Then what each optional effect costs and changes, against the base run: damping
// off, friction off, a perfect bond, the contact refresh buffer doubled. Writes a table
// (markdown), a CSV and a plot of the largest error in floors against seconds with its Pareto
// front (tools/plot_accuracy_cost.py).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/accuracy-cost/floor.h"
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

// The quantities of the study (issue 27), from first contact. NaN: the event did not occur.
struct Quantity {
  const char* label;
  double (*of)(const lg::BeamReport&);
};

double ply_break(const lg::BeamReport& r, const char* ply) {
  for (std::size_t b = 0; b < r.bodies.size() && b < r.first_break.size(); ++b)
    if (r.bodies[b] == ply) return (r.first_break[b] - r.contact.first) * 1e6;
  return NAN;
}

double ply_fragments(const lg::BeamReport& r, const char* ply) {
  for (const auto& f : r.fragments)
    if (f.body == ply) return static_cast<double>(f.count);
  return NAN;
}

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q{
      {"first break, top ply (us)", [](const lg::BeamReport& r) { return ply_break(r, "top"); }},
      {"first break, bottom ply (us)", [](const lg::BeamReport& r) { return ply_break(r, "bottom"); }},
      {"peak force (kN/m)", [](const lg::BeamReport& r) { return r.contact.peak / 1e3; }},
      {"full peak, 0.1 ms mean (kN/m)", [](const lg::BeamReport& r) { return r.seed.full_peak / 1e3; }},
      // NaN while the impactor still presses at the run's end (the force has not dropped for good).
      {"contact until zero for good (ms)",
       [](const lg::BeamReport& r) { return r.contact.at_end ? NAN : r.seed.duration * 1e3; }},
      {"fragments, top ply", [](const lg::BeamReport& r) { return ply_fragments(r, "top"); }},
      {"fragments, bottom ply", [](const lg::BeamReport& r) { return ply_fragments(r, "bottom"); }},
      {"broken joints", [](const lg::BeamReport& r) { return static_cast<double>(r.broken_joints); }},
      {"RF1 first arrival (us)", [](const lg::BeamReport& r) {
         return r.points.empty() ? NAN : (r.points[0].arrival_acceleration - r.contact.first) * 1e6;
       }}};
  return q;
}

// Which ply breaks first: "top", "bottom" or "neither" (a tie goes to the top).
std::string first_ply(const lg::BeamReport& r) {
  const double t = ply_break(r, "top"), b = ply_break(r, "bottom");
  if (std::isnan(t) && std::isnan(b)) return "neither";
  if (std::isnan(t)) return "bottom";
  if (std::isnan(b)) return "top";
  return b < t ? "bottom" : "top";
}

std::string num(double v) { return std::isnan(v) ? "none" : fmt::format("{:.4g}", v); }

// The floor of each quantity: 2 sd over the mesh seeds (NaN with fewer than two values).
std::vector<accuracy::Spread> seed_spreads(const std::vector<Outcome>& seeds) {
  std::vector<accuracy::Spread> out;
  for (const auto& q : quantities()) {
    std::vector<double> v;
    for (const auto& o : seeds) v.push_back(q.of(o.r));
    out.push_back(accuracy::spread(v));
  }
  return out;
}

double floor_of(const accuracy::Spread& s) { return 2.0 * s.sd; }

// The sweep: each configuration's values, its error in floors (|q - q_ref| / floor), and the
// largest of those for the plot. Returns the largest per run (NaN where no quantity has a floor).
std::vector<double> write_sweep(std::ofstream& md, const std::vector<Outcome>& sweep,
                                const std::vector<accuracy::Spread>& floors) {
  const auto& Q = quantities();
  md << "| run | fine (mm) | safety | triangles | steps | wall (s) | first ply |";
  for (const auto& q : Q) md << " " << q.label << " |";
  md << " largest error (floors) |\n|---|---|---|---|---|---|---|";
  for (std::size_t k = 0; k <= Q.size(); ++k) md << "---|";
  md << "\n";
  std::vector<double> largest;
  for (const auto& o : sweep) {
    double worst = NAN;
    md << fmt::format("| {} | {:.3g} | {:.2g} | {} | {} | {:.1f} | {} |", o.c.name, o.c.size * 1e3, o.c.safety,
                      o.triangles, o.steps, o.wall, first_ply(o.r));
    for (std::size_t k = 0; k < Q.size(); ++k) {
      const double v = Q[k].of(o.r), ref = Q[k].of(sweep.front().r), f = floor_of(floors[k]);
      std::string cell = num(v);
      if (std::isfinite(v) && std::isfinite(ref) && f > 0) {
        const double e = std::abs(v - ref) / f;
        worst = std::isnan(worst) ? e : std::max(worst, e);
        cell += fmt::format(" ({:.2g})", e);
      } else if (std::isnan(v) != std::isnan(ref)) {
        cell += " (differs)";
      }
      md << " " << cell << " |";
    }
    md << " " << (std::isnan(worst) ? std::string("n/a") : fmt::format("{:.2g}", worst)) << " |\n";
    largest.push_back(worst);
  }
  return largest;
}

// The answer per quantity: the reference, the floor, the cheapest configuration within it.
void write_answers(std::ofstream& md, const std::vector<Outcome>& sweep, const std::vector<Outcome>& seeds,
                   const std::vector<accuracy::Spread>& floors, int threads) {
  const auto& Q = quantities();
  std::vector<double> wall;
  for (const auto& o : sweep) wall.push_back(o.wall);
  md << "\n## Which mesh, which step, how many minutes\n\n"
     << fmt::format("The floor is 2 sd over the {} meshes; a configuration within it of the reference is as good as "
                    "the reference can tell. Minutes are this run's wall time on {} thread(s).\n\n",
                    seeds.size(), threads)
     << "| quantity | reference | meshes: mean, sd (n, none) | floor | cheapest within the floor | its minutes |\n"
     << "|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < Q.size(); ++k) {
    std::vector<double> v;
    for (const auto& o : sweep) v.push_back(Q[k].of(o.r));
    const double f = floor_of(floors[k]);
    const int i = accuracy::cheapest_within(v, wall, v.front(), f);
    md << fmt::format("| {} | {} | {}, {} ({}, {}) | {} | {} | {} |\n", Q[k].label, num(v.front()), num(floors[k].mean),
                      num(floors[k].sd), floors[k].n, floors[k].missing, num(f), i < 0 ? "none" : sweep[i].c.name,
                      i < 0 ? "-" : fmt::format("{:.2f}", sweep[i].wall / 60));
  }
  int bottom = 0, decided = 0;
  for (const auto& o : seeds) {
    const std::string p = first_ply(o.r);
    bottom += p == "bottom";
    decided += p != "neither";
  }
  const accuracy::Proportion pb = accuracy::wilson(bottom, decided);
  md << fmt::format("\nCracking order over the {} meshes: the bottom ply first in {} of the {} runs where a ply broke "
                    "(95 % interval {:.2f}-{:.2f}); the reference breaks the {} ply first.\n",
                    seeds.size(), bottom, decided, pb.lo, pb.hi, first_ply(sweep.front().r));
}

void write_effects(std::ofstream& md, const std::vector<Outcome>& eff) {
  if (eff.empty()) return;
  const auto& Q = quantities();
  md << "\n## What each optional effect costs and changes (against the base run)\n\n| effect | wall (s) | time vs base |";
  for (const auto& q : Q) md << " " << q.label << " |";
  md << "\n|---|---|---|";
  for (std::size_t k = 0; k < Q.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& o : eff) {
    md << fmt::format("| {} | {:.1f} | {:.3f} |", o.c.name, o.wall, o.wall / eff.front().wall);
    for (const auto& q : Q) md << " " << num(q.of(o.r)) << " |";
    md << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"accuracy-cost: accuracy against time on the laminated glass beam"};
  std::string makeup = "ANG-FTG", sizes = "2e-3,1e-3,5e-4,2.5e-4", safeties = "0.9,0.5,0.25";
  std::string out_dir = "results/accuracy-cost", doc = "results/accuracy-cost/accuracy-cost.md";
  double end_time = 5e-4;
  int threads = 1, mesh_seeds = 5;
  bool no_effects = false;
  std::vector<std::string> extra;
  app.add_option("--makeup", makeup, "beam make-up (scenes/lg-beam/<MAKEUP>.toml)");
  app.add_option("--sizes", sizes, "fine-zone sizes, m, comma-separated (finest is the reference)");
  app.add_option("--safety", safeties, "time-step safety factors, comma-separated (smallest is the reference)");
  app.add_option("--end-time", end_time, "end time of every run, s")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
  app.add_option("--out-dir", out_dir, "results of the runs");
  app.add_option("--doc", doc, "the table (markdown); the plot goes beside it");
  app.add_flag("--no-effects", no_effects, "skip the optional effects");
  app.add_option("--mesh-seeds", mesh_seeds, "randomised meshes at the second-finest size: the error floor (0: none)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--set", extra, "override a scene value in every run: KEY=VALUE");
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
        c.sets.insert(c.sets.end(), extra.begin(), extra.end());
        cases.push_back(c);
      }
    // Effects against the base: the second-finest size, the scene's own safety.
    const double base_size = S.size() > 1 ? S[1] : S[0];
    std::vector<std::string> base_sets = size_sets(base_size);
    base_sets.insert(base_sets.end(), extra.begin(), extra.end());
    std::vector<Case> effects, seed_cases;
    if (!no_effects) effects = effect_cases(spec, base_size, base_sets);
    for (int m = 0; m < mesh_seeds; ++m) {
      Case c{fmt::format("h{:.3g}mm-mesh{}", base_size * 1e3, m), base_size, spec.safety, base_sets};
      for (const char* b : {"top", "pvb", "bottom"}) c.sets.push_back(fmt::format("bodies.{}.mesh_seed={}", b, m));
      seed_cases.push_back(c);
    }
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
    std::vector<Outcome> sweep, eff, seeds;
    for (const auto& c : cases) sweep.push_back(run(c));
    for (const auto& c : seed_cases) seeds.push_back(run(c));
    for (const auto& c : effects) eff.push_back(run(c));
    const std::vector<accuracy::Spread> floors = seed_spreads(seeds);
    std::ofstream md(doc);
    std::string sets_text;
    for (const auto& e : extra) sets_text += " --set " + e;
    md << "# What accuracy costs in time\n\n"
       << fmt::format("Generated by `accuracy-cost --makeup {} --sizes {} --safety {} --mesh-seeds {} --end-time {:g} "
                      "--threads {}{}` (scenes/lg-beam/{}.toml shortened to {:g} ms). The reference is the finest, "
                      "smallest-step run ({}); times from first contact. In brackets, each error against it in "
                      "floors: the floor is 2 sd of the quantity over {} meshes at {:g} mm (mesh_seed 0-{} on the "
                      "glass and the PVB), so an error below 1 is not resolved by one run.\n\n",
                      makeup, sizes, safeties, mesh_seeds, end_time, threads, sets_text, makeup, end_time * 1e3,
                      sweep.front().c.name, mesh_seeds, base_size * 1e3, mesh_seeds - 1);
    const std::vector<double> largest = write_sweep(md, sweep, floors);
    write_answers(md, sweep, seeds, floors, threads);
    write_effects(md, eff);
    md.close();
    std::ofstream csv(fs::path(doc).replace_extension(".csv"));
    csv << "run,wall_s,largest_error\n";
    for (std::size_t k = 0; k < sweep.size(); ++k)
      if (std::isfinite(largest[k])) csv << fmt::format("{},{:.6g},{:.6g}\n", sweep[k].c.name, sweep[k].wall, largest[k]);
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
