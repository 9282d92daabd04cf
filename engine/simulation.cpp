#include "engine/simulation.h"

#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>
#include <cmath>

#include "engine/mass_scaling.h"
#include "engine/progress.h"
#include "engine/schedule.h"
#include "engine/timestep.h"

namespace shatter {

SampleClock::SampleClock(const Model& m) {
  last_step = static_cast<uint64_t>(std::ceil(m.end_time / m.dt - 1e-9));
  if (m.output.series_every > 0)
    series_stride = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(m.output.series_every / m.dt)));
  if (m.output.frames_every > 0)
    frame_stride = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(m.output.frames_every / m.dt)));
}

namespace {
void check_finite(const Model& m, const State& s) {
  const EnergyTotals& e = s.energy;
  if (std::isfinite(e.kinetic) && std::isfinite(e.strain) && std::isfinite(e.dissipated_damping)) return;
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    if (!std::isfinite(s.nodes.x[k]) || !std::isfinite(s.nodes.y[k]) || !std::isfinite(s.nodes.vx[k]) ||
        !std::isfinite(s.nodes.vy[k]))
      throw RuntimeFailure("non-finite state at t = " + std::to_string(s.time) + " s: node " + std::to_string(k) +
                           " of body \"" + m.bodies.name[m.nodes.body[k]] + "\" (reference position " +
                           std::to_string(m.nodes.x0[k]) + ", " + std::to_string(m.nodes.y0[k]) +
                           ") after system central_difference");
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    if (!std::isfinite(s.triangles.strain_energy[t]))
      throw RuntimeFailure("non-finite strain energy at t = " + std::to_string(s.time) + " s in triangle " +
                           std::to_string(t) + " (system elastic)");
  throw RuntimeFailure("non-finite energy total at t = " + std::to_string(s.time) + " s");
}
}  // namespace

std::string default_checkpoint_path(const std::string& result) {
  std::filesystem::path p(result);
  p.replace_extension(".checkpoint.h5");
  return p.string();
}

RunResult run_simulation(World& world, const RunOptions& options, spdlog::logger* log) {
  const Model& model = world.model;
  State& state = world.state;
  const Schedule schedule(model, static_cast<std::size_t>(options.threads));
  const SampleClock clock(model);
  const StepCheck step_check(model);
  std::unique_ptr<ResultWriter> writer;
  if (!options.output.empty()) {
    if (options.resume)
      writer = std::make_unique<ResultWriter>(model, state, options.output, options.resume->series_samples,
                                              options.resume->frames);
    else
      writer = std::make_unique<ResultWriter>(model, state, options.output, options.meta);
  }
  RunResult result;
  const std::string cp_path = options.checkpoint.empty() && !options.output.empty()
                                  ? default_checkpoint_path(options.output)
                                  : options.checkpoint;
  const uint64_t cp_stride = options.checkpoint_every > 0
                                 ? std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(options.checkpoint_every / model.dt)))
                                 : 0;
  auto checkpoint = [&] {
    if (!writer || cp_path.empty()) return;
    writer->flush(state);
    write_checkpoint(cp_path, model, state, {writer->samples_written(), writer->frames(), options.output});
    result.checkpoint = cp_path;
    if (log) log->info("checkpoint at step {} (t = {:.6g} s): {}", state.step, state.time, cp_path);
  };
  if (log && model.mr_end > model.mr_begin) log->info("Mooney-Rivlin triangles: {}", model.mr_end - model.mr_begin);
  if (log) {
    log->info("{} nodes, {} triangles, dt = {:.6g} s (stable estimate {:.6g} s, limited by {}), {} steps, {} threads",
              model.nodes.size(), model.triangles.size(), model.dt, model.dt_stable, model.dt_limiter,
              clock.last_step + 1, options.threads);
    if (model.mass_scaling.stable_step > 0) log->info("{}", mass_scaling_summary(model));
    log->info("schedule:\n{}", schedule.describe());
  }

  Progress progress(model.end_time, options.quiet, state.time, state.step);
  const uint64_t first_step = state.step;  // 0, or where a resumed run starts
  auto last_flush = std::chrono::steady_clock::now();
  tbb::task_arena arena(options.threads);
  uint64_t n = state.step;
  bool reported_unstable = false;
  // On a runtime failure the result is closed first, so that every sample up to the failure
  // is on disk for the diagnosis.
  auto close_on_failure = [&] {
    if (writer) writer->close(state, state.step, progress.elapsed());
  };
  arena.execute([&] {
   try {
    for (; n <= clock.last_step; ++n) {
      StepInfo info;
      info.n = n;
      info.dt = model.dt;
      info.t = static_cast<double>(n) * model.dt;
      info.sample = clock.sample(n);
      state.time = info.t;
      schedule.step(model, state, info);
      state.step = n + 1;
      if (info.sample) {
        if (writer) {
          writer->sample(model, state, info);
          if (clock.frame(n)) writer->frame(model, state, info.t);
          const auto now = std::chrono::steady_clock::now();
          if (clock.frame(n) || std::chrono::duration<double>(now - last_flush).count() > 2.0) {
            writer->flush(state);
            last_flush = now;
          }
        }
        // Checked after the sample is recorded, so that the failing state is in the result.
        check_finite(model, state);
        if (const std::string why = step_check(model, state); !why.empty())
          throw RuntimeFailure("t = " + std::to_string(info.t) + " s: " + why + " (system check_current_step)");
        if (log && state.energy.unstable_elements > 0 && !reported_unstable) {
          log->warn("t = {:.6g} s: {} Mooney-Rivlin elements have lost strong ellipticity (outside the stable range of "
                    "the fit); counted in /series/counts/unstable_elements", info.t, state.energy.unstable_elements);
          reported_unstable = true;
        }
        progress.update(info.t, n);
      }
      const bool stop = (options.stop && options.stop->load()) || n + 1 == options.stop_after_step;
      if (stop || (cp_stride && (n + 1) % cp_stride == 0 && n < clock.last_step)) checkpoint();
      if (stop) {
        result.stopped = true;
        break;
      }
    }
   } catch (const RuntimeFailure&) {
    close_on_failure();
    throw;
   }
  });
  state.time = static_cast<double>(state.step) * model.dt;
  result.steps = state.step;
  result.wall_seconds = progress.elapsed();
  if (writer) writer->close(state, result.steps, result.wall_seconds);
  progress.finish(result.stopped ? state.time : static_cast<double>(clock.last_step) * model.dt, result.steps);
  if (log) {
    const uint64_t ran = result.steps - first_step;
    const std::string resumed = first_step ? fmt::format("; resumed at step {}, {} steps in this run", first_step, ran) : "";
    log->info("done: {} steps in {:.3f} s ({:.3g} triangle-steps/s{})", result.steps, result.wall_seconds,
              static_cast<double>(ran) * model.triangles.size() / std::max(result.wall_seconds, 1e-9), resumed);
  }
  return result;
}

}  // namespace shatter
