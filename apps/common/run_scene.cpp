#include "apps/common/run_scene.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <ctime>
#include <filesystem>

#include "engine/core/subcycling.h"
#include "engine/setup/builder.h"
#include "engine/setup/continuation.h"
#include "engine/setup/mass_scaling.h"
#include "engine/core/memory_use.h"
#include "engine/setup/prestress.h"
#include "engine/setup/strength.h"
#include "gitinfo.h"

namespace shatter {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {
// The scene of a run: the file with its overrides, or for `--resume CP` without a scene the
// checkpoint's own scene text (after the first run's overrides), continuing its result file.
SceneSpec scene_of(const SceneRun& rq, const CheckpointSource* cp) {
  std::vector<std::string> sets = rq.sets;
  if (rq.end_time > 0) sets.push_back(fmt::format("time.end={:.17g}", rq.end_time));
  const std::string out = !rq.out.empty() ? rq.out : cp ? cp->result_file : std::string();
  if (!out.empty()) sets.push_back("output.file=\"" + out + "\"");
  if (!rq.scene.empty()) return load_scene_file(rq.scene, sets);
  if (!cp) throw SceneError(SourcePos{"(command line)", 0, 0}, "scene", "a scene file or --resume CHECKPOINT is needed");
  return load_scene_text(cp->scene_text, cp->scene_file, sets);
}
}  // namespace

SceneRunResult run_scene(const SceneRun& rq) {
  CheckpointSource source;
  if (!rq.resume.empty()) source = read_checkpoint_source(rq.resume);
  SceneSpec spec = scene_of(rq, rq.resume.empty() ? nullptr : &source);
  SetupOptions setup;
  setup.start = rq.resume.empty() ? StartState::relaxed : StartState::checkpoint;
  setup.watch = SetupWatch{rq.quiet, rq.stop};
  setup.threads = rq.threads;
  World w = build_world(spec, setup);
  SceneRunResult res;
  res.result = w.settings.output.file;
  res.dt = w.model.dt;
  res.triangles = w.model.triangles.size();
  if (auto dir = std::filesystem::path(res.result).parent_path(); !dir.empty()) std::filesystem::create_directories(dir);

  std::filesystem::path logpath(res.result);
  logpath.replace_extension(".log");
  auto err_sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  err_sink->set_level(rq.quiet ? spdlog::level::warn : spdlog::level::info);
  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(logpath.string(), rq.resume.empty());
  spdlog::logger log("shatter", {err_sink, file_sink});
  log.set_level(spdlog::level::info);
  log.flush_on(spdlog::level::info);  // the log file is complete up to a crash (messages are few)
  log.info("shatter {} ({}{}, {}), scene {}", SHATTER_VERSION, SHATTER_GIT_REVISION, SHATTER_GIT_DIRTY ? "-dirty" : "",
           SHATTER_BUILD_TYPE, rq.scene);
  log.info("command: {}", rq.command_line);
  if (w.report.relax.stopped) {
    log.warn("stopped by a signal during the set-up (the residual stress's static solve or relaxation): the run had "
             "not started and wrote no result; run it again to start over");
    res.status = 130;
    return res;
  }
  for (const auto& warning : w.report.warnings) log.warn("{}", warning);
  if (const std::string s = penalty_summary(w); !s.empty()) log.info("{}", s);
  if (const std::string s = step_bound_summary(w); !s.empty()) log.info("{}", s);
  if (const std::string s = subcycling_summary(w.model); !s.empty()) log.info("{}", s);
  if (const std::string s = viscous_summary(w); !s.empty()) log.info("{}", s);
  if (const std::string s = strength_summary(w.model); !s.empty()) log.info("{}", s);
  if (w.report.relax.steps || w.report.relax.from_checkpoint) log.info("{}", relax_summary(w.report.relax));
  if (w.report.mass_scaling.stable_step > 0) log.info("{}", mass_scaling_summary(w.report.mass_scaling, w.model.bodies));

  CheckpointInfo cp;
  if (!rq.resume.empty()) {
    cp = resume_checkpoint(rq.resume, w);
    log.info("resuming from {} at step {} (t = {:.6g} s)", rq.resume, w.state.step, w.state.time);
  }
  RunOptions opt;
  opt.checkpoint_every = rq.checkpoint_every >= 0 || rq.resume.empty() ? rq.checkpoint_every : cp.checkpoint_every;
  if (!rq.resume.empty()) opt.checkpoint = rq.resume;
  opt.stop = rq.stop;
  if (!rq.resume.empty()) opt.resume = &cp;
  opt.threads = rq.threads;
  opt.quiet = rq.quiet;
  opt.output = res.result;
  opt.meta.command_line = rq.command_line;
  opt.meta.threads = rq.threads;
  opt.meta.start_time = utc_now();
  try {
    res.run = run_simulation(w, opt, &log);
  } catch (const RuntimeFailure& e) {
    log.error("{}", e.what());
    log.flush();
    throw;
  }
  log.info("result: {} (ParaView: {})", res.result, ResultWriter::xdmf_path(res.result));
  const MemoryUse mem = component_memory(w.model, w.state);
  const double ntri = static_cast<double>(std::max<std::size_t>(w.model.triangles.size(), 1));
  log.info("memory: components {} ({:.0f} bytes per triangle), peak resident {} ({:.0f} bytes per triangle)",
           human_bytes(static_cast<double>(mem.total)), static_cast<double>(mem.total) / ntri,
           human_bytes(static_cast<double>(peak_resident())), static_cast<double>(peak_resident()) / ntri);
  if (res.run.stopped) {
    log.warn("stopped by a signal at step {}; resume with: shatter run --resume {}", res.run.steps, res.run.checkpoint);
    res.status = 130;
  }
  log.flush();
  return res;
}

}  // namespace shatter
