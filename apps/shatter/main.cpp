// shatter: the command line (design.md section 6).
//   shatter run SCENE.toml [-o OUT.h5] [--threads N] [--end-time T] [--set KEY=VALUE]... [--quiet]
//   shatter ensemble SCENE.toml --members N [--first-seed S] [--mesh-seeds] [--jobs J] --out-dir DIR [--set KEY=VALUE]...
//                    [--vary KEY=V1,V2,...]... [--end-time T] [--checkpoint-every T] [--quiet]
//                    [--slurm [--partition P] [--time T]]   (apps/common/ensemble.h)
//   shatter check SCENE.toml
//   shatter info OUT.h5
// Exit status: 0 success, 2 bad input (file, line and key named), 1 runtime failure.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "apps/common/ensemble.h"
#include "apps/common/run_scene.h"
#include "engine/core/subcycling.h"
#include "engine/setup/mass_scaling.h"
#include "engine/core/memory_use.h"
#include "engine/core/timestep.h"
#include "engine/setup/prestress.h"
#include "engine/setup/strength.h"
#include "engine/setup/builder.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/schedule.h"
#include "engine/run/simulation.h"

using namespace shatter;

namespace {

// What subcycling by power-of-two levels could give (issue 32: measure before building): a
// triangle whose limit is at least 2^k times the smallest steps every 2^k-th step (k <= 7), so
// the triangle updates per smallest step fall to the sum of 2^-k over the triangles. Joints and
// contact are left out; the figure is the bound on the triangle work alone.
std::string subcycling_estimate(const std::vector<double>& sorted_limits) {
  int count[8] = {0};
  double work = 0;
  for (double l : sorted_limits) {
    const int k = std::min(7, static_cast<int>(std::floor(std::log2(l / sorted_limits[0]))));
    ++count[k];
    work += std::ldexp(1.0, -k);
  }
  std::string levels;
  for (int k = 0; k < 8; ++k)
    if (count[k]) levels += fmt::format("{}{}: {}", levels.empty() ? "" : ", ", 1 << k, count[k]);
  return fmt::format("subcycling by power-of-two levels (the step multiples: triangles): {}; the triangle updates "
                     "would be {:.3f} of today's ({:.2f}x fewer)",
                     levels, work / static_cast<double>(sorted_limits.size()),
                     static_cast<double>(sorted_limits.size()) / work);
}

// The one piece of process-wide state: what the signal handler sets. The engine never sees
// it except through RunOptions::stop.
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

int cmd_check(const std::string& scene, const std::vector<std::string>& sets) {
  SceneSpec spec = load_scene_file(scene, sets);
  World w = build_world(spec);
  const Model& m = w.model;
  const Schedule sched(m);
  const StepClock clock(w);
  std::printf("scene %s: valid\n", scene.c_str());
  std::printf("bodies:\n");
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    std::size_t nn = 0, nt = 0;
    for (auto v : m.nodes.body) nn += (v == b);
    for (auto v : m.triangles.body) nt += (v == b);
    std::printf("  %-16s material %-12s %8zu nodes %8zu triangles\n", m.bodies.name[b].c_str(),
                m.materials.name[m.bodies.material[b]].c_str(), nn, nt);
  }
  std::printf("entities: %zu nodes, %zu triangles, %zu joints, %zu constrained nodes, %zu sensors\n", m.nodes.size(),
              m.triangles.size(), m.joints.size(), m.supports.size(), m.sensors.size());
  for (const auto& warning : w.report.warnings) std::printf("warning: %s\n", warning.c_str());
  if (const std::string s = penalty_summary(w); !s.empty()) std::printf("%s\n", s.c_str());
  if (const std::string s = step_bound_summary(w); !s.empty()) std::printf("%s\n", s.c_str());
  if (const std::string s = subcycling_summary(m); !s.empty()) std::printf("%s\n", s.c_str());
  if (const std::string s = viscous_summary(w); !s.empty()) std::printf("%s\n", s.c_str());
  if (const std::string s = strength_summary(m); !s.empty()) std::printf("%s\n", s.c_str());
  if (w.report.relax.steps) std::printf("%s\n", relax_summary(w.report.relax).c_str());
  if (w.report.mass_scaling.stable_step > 0)
    std::printf("%s\n", mass_scaling_summary(w.report.mass_scaling, m.bodies).c_str());
  std::printf("time step: estimate %.6g s (limited by %s), used %.6g s (safety %.3g), %llu steps to %.6g s\n",
              m.dt_stable, w.report.dt_limiter.c_str(), m.dt, m.dt / m.dt_stable,
              static_cast<unsigned long long>(clock.last_step() + 1), m.end_time);
  if (m.stop_probe != UINT32_MAX)
    std::printf("time.stop: the run ends earlier, once probe \"%s\" has had a force and then none for %.6g s\n",
                m.contact.probe_name[m.stop_probe].c_str(), m.stop_zero_for);
  // Where the step comes from: the spread of the per-triangle limits (a few small or badly
  // shaped triangles far below the median are what time.mass_scaling lifts).
  {
    const std::vector<double> rows = stiffness_row_sums(m);
    std::vector<double> lim(m.triangles.size());
    for (uint32_t t = 0; t < lim.size(); ++t) lim[t] = triangle_limit(m, rows, t).dt;
    std::sort(lim.begin(), lim.end());
    if (!lim.empty()) {
      auto q = [&](double f) { return lim[static_cast<std::size_t>(f * static_cast<double>(lim.size() - 1))]; };
      std::printf("triangle limits: smallest %.4g s, 0.1 %% %.4g s, 1 %% %.4g s, 10 %% %.4g s, median %.4g s\n", lim[0],
                  q(0.001), q(0.01), q(0.1), q(0.5));
      std::printf("%s\n", subcycling_estimate(lim).c_str());
    }
  }
  // Memory: every component column, and the heap the process holds once the world is built
  // (Gmsh finalised), which includes everything outside the components.
  const MemoryUse mem = component_memory(m, w.state);
  const double per_tri = m.triangles.size() ? 1.0 / static_cast<double>(m.triangles.size()) : 0.0;
  std::printf("memory: components %s (%.0f bytes per triangle), heap in use %s (%.0f bytes per triangle), "
              "peak resident %s\n",
              human_bytes(static_cast<double>(mem.total)).c_str(), static_cast<double>(mem.total) * per_tri,
              human_bytes(static_cast<double>(heap_in_use())).c_str(), static_cast<double>(heap_in_use()) * per_tri,
              human_bytes(static_cast<double>(peak_resident())).c_str());
  for (const auto& [name, b] : mem.parts)
    if (b) std::printf("  %-32s %10s %8.1f bytes per triangle\n", name.c_str(), human_bytes(static_cast<double>(b)).c_str(),
                       static_cast<double>(b) * per_tri);
  std::printf("systems:\n%s", sched.describe().c_str());
  return 0;
}

int cmd_run(SceneRun rq) {
  rq.stop = &g_stop;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return run_scene(rq).status;
}

int cmd_info(const std::string& path) {
  H5File f = H5File::open_read(path);
  std::printf("%s\n", path.c_str());
  for (const char* a : {"shatter_version", "git_revision", "build_type", "start_time", "scene_file", "command_line"})
    std::printf("  %-16s %s\n", a, f.read_attr_string("/meta", a).c_str());
  const auto nodes = f.shape("/mesh/nodes");
  const auto tris = f.shape("/mesh/triangles");
  std::printf("  mesh             %llu nodes, %llu triangles (bodies: %s)\n", static_cast<unsigned long long>(nodes[0]),
              static_cast<unsigned long long>(tris[0]), f.read_attr_string("/mesh", "body_names").c_str());
  const auto t = f.read_doubles("/series/time");
  std::size_t frames = 0;
  for (const auto& d : list_datasets(f))
    if (d.rfind("/frames/", 0) == 0 && d.find("/nodes/position") != std::string::npos) ++frames;
  std::printf("  series           %zu samples, t = %.6g .. %.6g s\n", t.size(), t.empty() ? 0.0 : t.front(),
              t.empty() ? 0.0 : t.back());
  std::printf("  frames           %zu\n", frames);
  if (!t.empty()) {
    for (const char* e : {"kinetic", "strain", "dissipated_damping", "external_work", "balance_error"}) {
      const auto v = f.read_doubles(std::string("/series/energy/") + e);
      std::printf("  energy/%-18s %.6g J/m (last sample)\n", e, v.back());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{"shatter: FEM/DEM simulation of laminated glass under impact"};
  app.require_subcommand(1);
  std::string scene, out, resume, info_file;
  std::vector<std::string> sets;
  int threads = 1;
  double end_time = -1, checkpoint_every = -1;
  bool quiet = false;

  auto* run = app.add_subcommand("run", "run a scene and write the HDF5 result (and .xdmf, .log beside it)");
  run->add_option("scene", scene, "scene file (TOML); with --resume it may be left out (the checkpoint holds it)");
  run->add_option("-o,--output", out, "result file (overrides output.file)");
  run->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
  run->add_option("--end-time", end_time, "end time, s (overrides time.end)");
  run->add_option("--set", sets, "override a scene value by its dotted key: KEY=VALUE");
  run->add_option("--checkpoint-every", checkpoint_every, "checkpoint interval, s (written to OUT.checkpoint.h5)");
  run->add_option("--resume", resume, "continue the run of a checkpoint (to a later --end-time, or with another output cadence), "
                  "appending to its result");
  run->add_flag("--quiet", quiet, "no progress on stderr");

  EnsembleOptions eo;
  auto* ens = app.add_subcommand("ensemble", "run a scene once per seed (every `seed` key set to S + k - 1) and summarise");
  ens->add_option("scene", eo.scene, "scene file (TOML)")->required();
  ens->add_option("--members", eo.members, "members (per --vary case)")->required()->check(CLI::Range(1, 1000000));
  ens->add_option("--first-seed", eo.first_seed, "seed of member 1 (default 1)");
  ens->add_flag("--mesh-seeds", eo.mesh_seeds, "every `mesh_seed` key takes the member's seed too: members differ "
                "in their meshes as well as their strengths");
  ens->add_option("--jobs", eo.jobs, "members at once, one thread each (default: the cores)")->check(CLI::Range(1, 4096));
  ens->add_option("--out-dir", eo.out_dir, "folder of the members' results and the summary")->required();
  ens->add_option("--set", eo.sets, "override a scene value for every member: KEY=VALUE");
  ens->add_option("--vary", eo.vary, "KEY=V1,V2,...: one case per value (several --vary: every combination)");
  ens->add_option("--end-time", eo.end_time, "end time, s (overrides time.end)");
  ens->add_option("--checkpoint-every", eo.checkpoint_every, "each member's checkpoint interval, s");
  ens->add_flag("--quiet", eo.quiet, "no progress on stderr");
  ens->add_flag("--slurm", eo.slurm, "submit a Slurm job array and a gather job instead of running here");
  ens->add_option("--partition", eo.partition, "Slurm partition (with --slurm)");
  ens->add_option("--time", eo.time_limit, "Slurm time limit per member, e.g. 2:00:00 (with --slurm)");
  ens->add_option("--member", eo.member, "run only member K, here (what a Slurm task and the local pool run)");
  ens->add_flag("--gather", eo.gather, "only write the summary from the members' files");

  auto* check = app.add_subcommand("check", "validate and mesh a scene; print counts, dt, memory and the systems");
  check->add_option("scene", scene, "scene file (TOML)")->required();
  check->add_option("--set", sets, "override a scene value by its dotted key: KEY=VALUE");

  auto* info = app.add_subcommand("info", "summary of a result file");
  info->add_option("file", info_file, "result file (HDF5)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (*run) {
      return cmd_run({scene, sets, out, threads, end_time, quiet, command_line, checkpoint_every, resume, nullptr});
    }
    if (*ens) {
      std::error_code ec;
      eo.self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
      if (ec) eo.self = argv[0];
      eo.command_line = command_line;
      eo.stop = &g_stop;
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      sigset_t mask;  // a member of a local pool starts with them blocked (apps/common/ensemble.cpp)
      sigemptyset(&mask);
      sigaddset(&mask, SIGINT);
      sigaddset(&mask, SIGTERM);
      sigprocmask(SIG_UNBLOCK, &mask, nullptr);
      return run_ensemble(eo);
    }
    if (*check) return cmd_check(scene, sets);
    if (*info) return cmd_info(info_file);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "\nshatter: error: %s\n", e.what());
    return 2;
  } catch (const RuntimeFailure& e) {
    std::fprintf(stderr, "\nshatter: runtime failure: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nshatter: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
