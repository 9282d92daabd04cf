#include "engine/run/simulation.h"

#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>
#include <cmath>

#include "engine/run/progress.h"
#include "engine/run/schedule.h"
#include "engine/core/timestep.h"

namespace shatter {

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

// The step check after sample step n (the state at t^{n+1}): a fixed dt is diagnosed; the auto
// step follows the current shape on regular samples (engine/run/clock.h). Throws RuntimeFailure
// with the diagnosis; logs each change of the step.
void check_step(const Model& model, State& state, const StepCheck& check, StepClock& clock, uint64_t n,
                spdlog::logger* log) {
  const double t = clock.time(n) + clock.dt();
  auto fail = [&](const std::string& why) {
    throw RuntimeFailure("t = " + std::to_string(clock.time(n)) + " s: " + why + " (system check_current_step)");
  };
  if (!model.dt_auto) {
    // A step held at the estimate (subcycling) takes the auto step's slack for rounding.
    const double dt = model.dt_held ? model.dt / (1 + 1e-3) : model.dt;
    if (const std::string why = check.diagnose(model, state, check.limit(model, state, dt), dt); !why.empty())
      fail(why);
    return;
  }
  if (!clock.regular_sample(n)) return;
  const double dt = clock.dt(), dt_first = model.dt;
  const CurrentLimit l = check.limit(model, state, std::max(dt, dt_first) / model.safety);
  if (l.inverted) fail(check.diagnose(model, state, l, dt));
  const double next = adapted_dt(dt, dt_first, model.safety, l.dt);
  if (!clock.change(n + 1, next)) return;
  state.clock = clock.state();
  if (log) {
    const auto& T = model.triangles;
    const std::string by = l.triangle == CurrentLimit::none
                               ? std::string("every triangle clears the first step")
                               : fmt::format("triangle {} of body \"{}\" at {:.6g} s", l.triangle,
                                             model.bodies.name[T.body[l.triangle]], l.dt);
    log->info("t = {:.6g} s: dt {:.6g} -> {:.6g} s (current stable limit: {}; change {})", t, dt, next, by,
              clock.state().changes);
  }
}

void log_start(const World& w, const Schedule& schedule, const StepClock& clock, int threads,
               spdlog::logger* log) {
  if (!log) return;
  const Model& model = w.model;
  if (model.mr_end > model.mr_begin) log->info("Mooney-Rivlin triangles: {}", model.mr_end - model.mr_begin);
  log->info("{} nodes, {} triangles, dt = {:.6g} s (stable estimate {:.6g} s, limited by {}{}), {} steps, {} threads",
            model.nodes.size(), model.triangles.size(), clock.dt(), model.dt_stable, w.report.dt_limiter,
            model.dt_auto ? "; auto: follows the current shape" : "", clock.last_step() + 1, threads);
  log->info("schedule:\n{}", schedule.describe());
}

// One run of the loop from state.step to the clock's last step, with its writer and checkpoints.
class Loop {
 public:
  Loop(World& world, const RunOptions& options, spdlog::logger* log)
      : world_(world), model_(world.model), state_(world.state), options_(options), log_(log),
        schedule_(model_, static_cast<std::size_t>(options.threads)),
        clock_(model_, world.settings.output, state_), check_(model_),
        progress_(model_.end_time, options.quiet, state_.time, state_.step) {
    state_.clock = clock_.state();
    clock_.set_checkpoint_every(options.checkpoint_every);
    if (!options.output.empty()) {
      cp_path_ = options.checkpoint.empty() ? default_checkpoint_path(options.output) : options.checkpoint;
      if (options.resume)
        writer_ = std::make_unique<ResultWriter>(world_, options.output, options.resume->series_samples,
                                                 options.resume->frames);
      else
        writer_ = std::make_unique<ResultWriter>(world_, options.output, options.meta);
    }
    log_start(world_, schedule_, clock_, options.threads, log);
  }

  RunResult run() {
    const uint64_t first_step = state_.step, first_changes = state_.clock.changes;
    tbb::task_arena arena(options_.threads);
    arena.execute([&] {
      try {
        steps();
      } catch (const RuntimeFailure&) {
        // The result is closed first, so that every sample up to the failure is on disk.
        if (writer_) writer_->close(state_, state_.step, progress_.elapsed());
        throw;
      }
    });
    state_.time = clock_.time(state_.step);
    result_.steps = state_.step;
    result_.wall_seconds = progress_.elapsed();
    result_.dt_changes = state_.clock.changes - first_changes;
    if (!result_.stopped && options_.checkpoint_every > 0) checkpoint(true);
    if (result_.released) result_.released_at = state_.release[2];  // the time of its last sample
    if (writer_) writer_->close(state_, result_.steps, result_.wall_seconds, result_.released_at);
    progress_.finish(result_.stopped || result_.released ? state_.time : clock_.time(clock_.last_step()), result_.steps);
    if (log_) {
      const uint64_t ran = result_.steps - first_step;
      const std::string resumed = first_step ? fmt::format("; resumed at step {}, {} steps in this run", first_step, ran) : "";
      if (result_.released)
        log_->info("t = {:.6g} s: probe \"{}\" has had no force for {:.6g} s since {:.6g} s: the run ends here "
                   "(time.stop)", state_.time, model_.contact.probe_name[model_.stop_probe], model_.stop_zero_for,
                   state_.release[1]);
      log_->info("done: {} steps in {:.3f} s ({:.3g} triangle-steps/s{}){}", result_.steps, result_.wall_seconds,
                 static_cast<double>(ran) * model_.triangles.size() / std::max(result_.wall_seconds, 1e-9), resumed,
                 model_.dt_auto ? fmt::format("; dt changed {} times, last {:.6g} s", result_.dt_changes,
                                              state_.clock.dt)
                                : std::string());
    }
    return result_;
  }

 private:
  void steps() {
    // A run that time.stop ended is continued as ended (the sample time it ended at is in the
    // watch: a checkpoint written between samples must not end a run that has not).
    if (model_.stop_probe != UINT32_MAX && !std::isnan(state_.release[2])) {
      result_.released = true;
      return;
    }
    for (uint64_t n = state_.step; n <= clock_.last_step(); ++n) {
      const StepInfo info = clock_.info(n);
      state_.time = info.t;
      schedule_.step(model_, state_, info);
      state_.step = n + 1;
      if (info.sample) {
        after_sample(info);
        if (released_at_sample(info.t)) {
          // The state it ends in is a frame, as a run's last step is (the checkpoint marks it
          // as written only because the run ended there).
          if (writer_ && !clock_.frame(n)) writer_->frame(model_, state_, info.t);
          result_.released = true;
          break;
        }
      }
      const bool stop = (options_.stop && options_.stop->load()) || n + 1 == options_.stop_after_step;
      if (stop || clock_.checkpoint(n)) checkpoint(false);
      if (stop) {
        result_.stopped = true;
        break;
      }
    }
  }

  // time.stop at the sample time t: the watch keeps the probe's first and last force (any
  // component nonzero); true, with t kept as the end, once the force rose and has been zero for
  // time.stop.zero_for.
  bool released_at_sample(double t) {
    if (model_.stop_probe == UINT32_MAX) return false;
    auto& w = state_.release;
    const uint32_t p = model_.stop_probe;
    if (state_.contact.probe_fx[p] != 0 || state_.contact.probe_fy[p] != 0) {
      if (std::isnan(w[0])) w[0] = t;
      w[1] = t;
      return false;
    }
    if (std::isnan(w[1]) || t - w[1] < model_.stop_zero_for) return false;
    w[2] = t;
    return true;
  }

  void after_sample(const StepInfo& info) {
    const uint64_t n = info.n;
    if (writer_) {
      writer_->sample(model_, state_, info);
      if (clock_.frame(n)) writer_->frame(model_, state_, info.t);
      const auto now = std::chrono::steady_clock::now();
      if (clock_.frame(n) || std::chrono::duration<double>(now - last_flush_).count() > 2.0) {
        writer_->flush(state_);
        last_flush_ = now;
      }
    }
    // Checked after the sample is recorded, so that the failing state is in the result.
    check_finite(model_, state_);
    check_step(model_, state_, check_, clock_, n, log_);
    if (log_ && state_.energy.unstable_elements > 0 && !reported_unstable_) {
      log_->warn("t = {:.6g} s: {} Mooney-Rivlin elements have lost strong ellipticity (outside the stable range of "
                 "the fit); counted in /series/counts/unstable_elements", info.t, state_.energy.unstable_elements);
      reported_unstable_ = true;
    }
    progress_.update(info.t, n);
  }

  // `at_end`: the run's last step is done; the samples and frames it wrote only because the
  // run ended there are marked, so that a continued run leaves them out (engine/io/checkpoint.h).
  void checkpoint(bool at_end) {
    if (!writer_ || cp_path_.empty()) return;
    writer_->flush(state_);
    CheckpointInfo info{writer_->samples_written(), writer_->frames(), options_.output};
    info.checkpoint_every = options_.checkpoint_every;
    if (at_end) {
      const uint64_t last = state_.step - 1;  // the clock's last step, or the step time.stop ended the run at
      info.end_sample = !clock_.regular_sample(last);
      info.end_frame = !clock_.regular_frame(last);
    }
    write_checkpoint(cp_path_, world_, info);
    result_.checkpoint = cp_path_;
    if (log_) log_->info("checkpoint at step {} (t = {:.6g} s): {}", state_.step, state_.time, cp_path_);
  }

  const World& world_;
  const Model& model_;
  State& state_;
  const RunOptions& options_;
  spdlog::logger* log_;
  const Schedule schedule_;
  StepClock clock_;
  const StepCheck check_;
  Progress progress_;
  std::unique_ptr<ResultWriter> writer_;
  std::string cp_path_;
  RunResult result_;
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
  bool reported_unstable_ = false;
};
}  // namespace

std::string default_checkpoint_path(const std::string& result) {
  std::filesystem::path p(result);
  p.replace_extension(".checkpoint.h5");
  return p.string();
}

RunResult run_simulation(World& world, const RunOptions& options, spdlog::logger* log) {
  return Loop(world, options, log).run();
}

}  // namespace shatter
