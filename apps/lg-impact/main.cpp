// lg-impact: the seed's laminated glass beam for one make-up or all of them.
//   lg-impact [MAKEUP... | all] [--fine SIZE] [--end-time T] [--threads N] [--out-dir DIR]
//             [--scenes DIR] [--set KEY=VALUE]... [--pictures T1,T2,...] [--no-pictures] [--quiet]
//             [--checkpoint-every T] [--analyse-only] [--undamped-speeds] [--members N [--jobs J] [--first-seed S] [--mesh-seeds]]
// For each make-up it runs scenes/lg-beam/<MAKEUP>.toml with every refinement size set to
// SIZE (the fine zone), and writes beside the result DIR/<MAKEUP>.h5 a folder DIR/<MAKEUP>/
// with summary.json (impact force peak and contact duration, peak stress and acceleration
// and the first arrival at RF1-RF3, the wave speeds between them, first break time of each
// ply, energy balance), force.csv, and the pictures (tools/lg_pictures.py): force history,
// reference points, energy balance, crack pattern and delamination at the chosen times.
// With --members N each make-up runs as an ensemble of <MAKEUP>-weibull.toml (surface flaw
// strengths drawn per member) in DIR/<MAKEUP>-ensemble/ (apps/lg-impact/ensemble.h).
// Exit status as shatter: 0, 1 runtime failure, 2 bad input, 130 stopped by a signal.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/common/run_scene.h"
#include "apps/lg-impact/analysis.h"
#include "apps/lg-impact/ensemble.h"
#include "engine/io/hdf5_file.h"
#include "engine/setup/scene.h"

using namespace shatter;
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

const std::vector<std::string> kMakeups = {"ANG-FTG", "FTG-ANG", "HSG-FTG", "FTG-HSG", "HSG-HSG", "FTG-FTG", "ANG-ANG"};

// Mass per unit thickness of the body named "impactor" (kg/m), from its shape.
double impactor_mass(const SceneSpec& s) {
  for (const auto& b : s.bodies) {
    if (b.name != "impactor" || b.shape.type != ShapeSpec::Type::impactor) continue;
    const auto& sh = b.shape;
    const double r = sh.radius;
    const double area = sh.width * (sh.height - r) + 0.5 * M_PI * r * r;
    return s.materials[b.material].density * area;
  }
  return 0;
}

// The stepping time of the last finished run, from its log ("done: N steps in S s"), with the
// segments it was resumed from (a "done" line that says "resumed at" adds to the ones before
// it; one that does not starts a new run); 0 if none.
double wall_seconds_from_log(const std::string& log) {
  std::ifstream in(log);
  double wall = 0;
  for (std::string line; std::getline(in, line);) {
    const auto p = line.find("] done: ");
    if (p == std::string::npos) continue;
    const auto q = line.find(" steps in ", p);
    if (q == std::string::npos) continue;
    const double s = std::atof(line.c_str() + q + 10);
    wall = line.find("resumed at step", q) != std::string::npos ? wall + s : s;
  }
  return wall;
}

// The --set overrides that give every refinement of the scene the size `size` (the fine zone).
std::vector<std::string> fine_zone_sets(const SceneSpec& spec, double size) {
  std::vector<std::string> sets;
  for (const auto& b : spec.bodies)
    for (std::size_t i = 0; i < b.refine.size(); ++i) sets.push_back(fmt::format("bodies.{}.refine.{}.size={:.17g}", b.name, i, size));
  return sets;
}

// The same beam without the glass's damping (every cracking material's damping 0; the rubber
// keeps its own), at a 2 mm fine zone to 0.12 ms on
// the run's threads: the P-front speeds by the same picks (issue 29: the damped precursor named
// beside the wave it runs ahead of). The result goes beside the main one, DIR/<MAKEUP>-undamped.h5.
void undamped_speeds(const std::string& scene, const SceneSpec& spec, const std::string& out_dir,
                     const std::string& makeup, int threads, const std::vector<lg::PointSpec>& points,
                     lg::BeamReport& rep) {
  constexpr double kFine = 0.002, kEnd = 1.2e-4;
  SceneRun rq;
  rq.scene = scene;
  for (const auto& m : spec.materials)
    if (m.damping > 0 && m.fracture.present) rq.sets.push_back(fmt::format("materials.{}.damping=0", m.name));
  for (const auto& set : fine_zone_sets(spec, kFine)) rq.sets.push_back(set);
  rq.out = (fs::path(out_dir) / (makeup + "-undamped.h5")).string();
  rq.threads = threads;
  rq.end_time = kEnd;
  rq.quiet = true;
  rq.stop = &g_stop;
  const SceneRunResult res = run_scene(rq);
  if (res.status != 0) return;
  const lg::BeamReport u = lg::analyse(res.result, makeup, points);
  rep.speed_undamped = u.speed_acceleration;
  rep.undamped_fine = kFine;
  rep.undamped_end = kEnd;
}

int run_makeup(const std::string& makeup, const std::string& scenes, const std::string& out_dir, double fine,
               double end_time, int threads, const std::vector<std::string>& user_sets, bool quiet,
               const std::string& pictures, const std::string& command_line, double checkpoint_every,
               bool analyse_only, bool resume, bool undamped) {
  const std::string scene = (fs::path(scenes) / (makeup + ".toml")).string();
  const SceneSpec spec = load_scene_file(scene, user_sets);
  std::vector<std::string> sets = user_sets;
  double fine_used = fine;
  if (fine > 0) {
    for (const auto& set : fine_zone_sets(spec, fine)) sets.push_back(set);
  } else {
    for (const auto& b : spec.bodies)
      if (!b.refine.empty()) fine_used = b.refine.back().size;
  }
  SceneRun rq;
  rq.scene = scene;
  rq.sets = sets;
  rq.out = (fs::path(out_dir) / (makeup + ".h5")).string();
  rq.threads = threads;
  rq.end_time = end_time;
  rq.quiet = quiet;
  rq.command_line = command_line;
  rq.stop = &g_stop;
  rq.checkpoint_every = checkpoint_every;
  if (resume) {
    rq.resume = (fs::path(out_dir) / (makeup + ".checkpoint.h5")).string();
    if (!fs::exists(rq.resume))
      throw std::runtime_error(fmt::format("--resume: no checkpoint {} (write one with --checkpoint-every)", rq.resume));
    // The checkpoint's own scene (the first run's --fine and --set included); what is given
    // now applies on top of it, and must agree with it in everything but time and output.
    rq.scene.clear();
    if (fine <= 0) rq.sets = user_sets;
    const SceneSpec ran = load_scene_text(read_checkpoint_source(rq.resume).scene_text, scene);
    for (const auto& b : ran.bodies)
      if (!b.refine.empty()) fine_used = b.refine[0].size;
  }
  const double mass = impactor_mass(spec);
  std::fprintf(stderr, "lg-impact %s: fine zone %.4g mm, impactor %.2f kg per m of thickness\n", makeup.c_str(),
               fine_used * 1e3, mass);
  SceneRunResult res;
  if (analyse_only) {
    res.result = rq.out;
    const H5File f = H5File::open_read(res.result);
    res.dt = f.read_attr_double("/meta", "dt");
    res.triangles = static_cast<std::size_t>(f.shape("/mesh/triangles")[0]);
    const auto t = f.read_doubles("/series/time");
    // The step count the run wrote when it closed; a result that was not closed (a crash)
    // lacks it: then the last sample's step index.
    try {
      res.run.steps = static_cast<uint64_t>(std::llround(f.read_attr_double("/meta", "steps")));
    } catch (const std::exception&) {
      res.run.steps = res.dt > 0 && !t.empty() ? static_cast<uint64_t>(std::llround(t.back() / res.dt)) : 0;
    }
    res.run.wall_seconds = wall_seconds_from_log(fs::path(res.result).replace_extension(".log").string());
    // The run's own scene (after its overrides) says which fine size and threads it used.
    const SceneSpec ran = load_scene_text(f.read_string("/meta/scene"), res.result);
    for (const auto& b : ran.bodies)
      if (!b.refine.empty()) fine_used = b.refine[0].size;
    threads = static_cast<int>(f.read_attr_double("/meta", "threads"));
  } else {
    res = run_scene(rq);
    if (res.status != 0) return res.status;
  }

  std::vector<lg::PointSpec> points;
  for (const auto& s : spec.sensors) points.push_back({s.name, s.point[0], s.point[1]});
  lg::BeamReport rep = lg::analyse(res.result, makeup, points);
  rep.dt = res.dt;
  rep.steps = res.run.steps;
  rep.wall_seconds = res.run.wall_seconds;
  rep.threads = threads;
  rep.fine_size = fine_used;
  rep.triangles = res.triangles;
  rep.impactor_mass = mass;
  if (undamped) undamped_speeds(scene, spec, out_dir, makeup, threads, points, rep);
  const fs::path dir = fs::path(out_dir) / makeup;
  fs::create_directories(dir);
  {
    std::ofstream o(dir / "summary.json");
    o << lg::to_json(rep);
  }
  lg::write_force_csv(res.result, (dir / "force.csv").string());
  std::fprintf(stderr, "lg-impact %s: peak force %.4g kN/m at %.4g ms, contact %.4g ms%s, %llu steps in %.1f s\n",
               makeup.c_str(), rep.contact.peak * 1e-3, rep.contact.t_peak * 1e3, rep.contact.duration * 1e3,
               rep.contact.at_end ? " (still in contact at the end)" : "",
               static_cast<unsigned long long>(rep.steps), rep.wall_seconds);
  if (!pictures.empty()) {
    const std::string cmd = fmt::format("/usr/bin/python3 '{}/tools/lg_pictures.py' '{}' '{}' --times '{}'",
                                        SHATTER_SOURCE_DIR, res.result, dir.string(), pictures);
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "lg-impact %s: the pictures failed (%s)\n", makeup.c_str(), cmd.c_str());
      return 1;
    }
  }
  std::printf("%s: result %s (ParaView %s), summary and pictures in %s/\n", makeup.c_str(), res.result.c_str(),
              fs::path(res.result).replace_extension(".xdmf").c_str(), dir.c_str());
  return 0;
}

// --members: each make-up's -weibull scene as an ensemble (apps/lg-impact/ensemble.h).
// `base` carries what every make-up's ensemble shares (members, jobs, seeds, end, checkpoints,
// the user's --set, quiet, the command line); each gets its scene, fine zone and folder here.
int run_ensembles(const std::vector<std::string>& makeups, const std::string& scenes, const std::string& out_dir,
                  double fine, const EnsembleOptions& base, bool analyse_only) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  int worst = 0;
  for (const auto& m : makeups) {
    lg::BeamEnsemble be;
    be.makeup = m;
    be.analyse_only = analyse_only;
    EnsembleOptions& e = be.ensemble;
    e = base;
    e.scene = (fs::path(scenes) / (m + "-weibull.toml")).string();
    if (!fs::exists(e.scene))
      throw SceneError(SourcePos{e.scene, 0, 0}, "--members",
                       "no strength-distribution scene for " + m + " (tools/lg_beam_scenes.py writes <MAKEUP>-weibull.toml)");
    if (fine > 0)
      for (const auto& set : fine_zone_sets(load_scene_file(e.scene, base.sets), fine)) e.sets.push_back(set);
    e.out_dir = (fs::path(out_dir) / (m + "-ensemble")).string();
    e.self = (self.parent_path() / "shatter").string();
    e.stop = &g_stop;
    std::fprintf(stderr, "lg-impact %s: %d members of %s in %s\n", m.c_str(), e.members, e.scene.c_str(), e.out_dir.c_str());
    const int status = lg::run_beam_ensemble(be);
    if (status == 130) return status;
    worst = std::max(worst, status);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"lg-impact: the laminated glass beam impact of the seed, per glass make-up"};
  std::vector<std::string> makeups{"ANG-FTG"}, sets;
  double fine = -1, end_time = -1;
  int threads = 1;
  std::string out_dir = "results/lg-beam", scenes = std::string(SHATTER_SOURCE_DIR) + "/scenes/lg-beam";
  std::string pictures = "2.5e-4,1e-3,2.5e-3,5e-3";
  bool quiet = false, no_pictures = false, analyse_only = false, resume = false, undamped = false;
  double checkpoint_every = -1;
  int members = 0, jobs = 0;
  uint64_t first_seed = 1;
  app.add_option("makeup", makeups,
                 "make-ups (ANG-FTG FTG-ANG HSG-FTG FTG-HSG HSG-HSG FTG-FTG ANG-ANG) or all; NAME-rs or all-rs: with "
                 "residual stress");
  app.add_option("--fine", fine, "fine-zone mesh size, m (every refinement of the scene; default the scene's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--end-time", end_time, "end time, s (default the scene's, 5 ms)")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
  app.add_option("--out-dir", out_dir, "where results go (default results/lg-beam)");
  app.add_option("--scenes", scenes, "folder of the <MAKEUP>.toml scenes");
  app.add_option("--set", sets, "override a scene value by its dotted key: KEY=VALUE");
  app.add_option("--pictures", pictures, "times of the crack and delamination pictures, s (nearest frames)");
  app.add_flag("--no-pictures", no_pictures, "no PNG pictures");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  app.add_option("--checkpoint-every", checkpoint_every, "checkpoint interval, s (DIR/<MAKEUP>.checkpoint.h5)");
  app.add_flag("--analyse-only", analyse_only,
               "do not run: analyse and draw the existing DIR/<MAKEUP>.h5; with --members, write beam.csv and "
               "beam.json from the members done so far");
  app.add_flag("--undamped-speeds", undamped,
               "also run the beam without the glass's damping at a 2 mm fine zone to 0.12 ms: its P-front speeds in summary.json "
               "(wave_speeds_undamped), beside the damped precursor's");
  app.add_flag("--resume", resume,
               "continue each make-up from DIR/<MAKEUP>.checkpoint.h5 with the first run's scene, --fine and "
               "--set (stored in the checkpoint); --end-time may be later than the first run's, the thread count "
               "may differ: results do not depend on either");
  app.add_option("--members", members, "run each make-up as an ensemble of this many members of its -weibull scene")
      ->check(CLI::Range(1, 100000));
  app.add_option("--jobs", jobs, "with --members: members at once, one thread each (default: the cores)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--first-seed", first_seed, "with --members: the seed of member 1 (default 1)");
  bool mesh_seeds = false;
  app.add_flag("--mesh-seeds", mesh_seeds, "with --members: each member's plies and PVB on the mesh of its own seed "
               "(every mesh_seed key set to the member's seed) as well as its own strengths");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (makeups.size() == 1 && makeups[0] == "all") makeups.assign(kMakeups.begin(), kMakeups.end() - 1);
  if (makeups.size() == 1 && makeups[0] == "all-rs") {
    makeups.clear();
    for (std::size_t i = 0; i + 1 < kMakeups.size(); ++i) makeups.push_back(kMakeups[i] + "-rs");
  }
  for (const auto& m : makeups)
    if (std::find(kMakeups.begin(), kMakeups.end(), m.size() > 3 && m.compare(m.size() - 3, 3, "-rs") == 0
                                                        ? m.substr(0, m.size() - 3)
                                                        : m) == kMakeups.end()) {
      std::fprintf(stderr, "lg-impact: error: unknown make-up \"%s\" (known: ANG-FTG FTG-ANG HSG-FTG FTG-HSG HSG-HSG "
                   "FTG-FTG ANG-ANG, or all for the first six; with -rs: the residual stress scenes, all-rs)\n", m.c_str());
      return 2;
    }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (members > 0) {
      EnsembleOptions base;
      base.sets = sets;
      base.members = members;
      base.jobs = jobs;
      base.first_seed = first_seed;
      base.mesh_seeds = mesh_seeds;
      base.end_time = end_time;
      base.checkpoint_every = checkpoint_every;
      base.quiet = quiet;
      base.command_line = command_line;
      return run_ensembles(makeups, scenes, out_dir, fine, base, analyse_only);
    }
    for (const auto& m : makeups) {
      const int status = run_makeup(m, scenes, out_dir, fine, end_time, threads, sets, quiet,
                                    no_pictures ? "" : pictures, command_line, checkpoint_every,
                                    analyse_only, resume, undamped);
      if (status != 0) return status;
    }
  } catch (const SceneError& e) {
    std::fprintf(stderr, "\nlg-impact: error: %s\n", e.what());
    return 2;
  } catch (const RuntimeFailure& e) {
    std::fprintf(stderr, "\nlg-impact: runtime failure: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nlg-impact: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
