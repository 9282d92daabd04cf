#include "engine/run/clock.h"

#include <algorithm>
#include <cmath>

namespace shatter {

StepClock::StepClock(const Model& model, const OutputSettings& output, const State& state)
    : end_(model.end_time), series_every_(output.series_every), frames_every_(output.frames_every),
      cycle_(uint64_t{1} << model.subcycling) {
  c_ = state.clock;
  if (!(c_.dt > 0)) c_ = ClockState{model.dt, 0, 0, 0, 0};
  derive();
}

StepClock::StepClock(const World& w) : StepClock(w.model, w.settings.output, State{}) {}

namespace {
uint64_t stride(double every, double dt) {
  return every > 0 ? std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(every / dt))) : 0;
}
// v up to a multiple of `cycle` (a power of two), and to the nearest one (at least one cycle).
uint64_t whole_cycles(uint64_t v, uint64_t cycle) { return (v + cycle - 1) & ~(cycle - 1); }
uint64_t nearest_cycles(uint64_t v, uint64_t cycle) { return v ? std::max(cycle, (v + cycle / 2) & ~(cycle - 1)) : 0; }
}  // namespace

void StepClock::derive() {
  const double left = (end_ - c_.anchor_time) / c_.dt;
  last_step_ = c_.anchor_step + static_cast<uint64_t>(std::max(0.0, std::ceil(left - 1e-9)));
  series_stride_ = std::max<uint64_t>(1, stride(series_every_, c_.dt));
  frame_stride_ = stride(frames_every_, c_.dt);
  cp_stride_ = stride(checkpoint_every_, c_.dt);
  if (cycle_ > 1) {  // subcycling: whole cycles, where every level is due (engine/core/subcycling.h)
    last_step_ = whole_cycles(last_step_, cycle_);
    series_stride_ = nearest_cycles(series_stride_, cycle_);
    frame_stride_ = nearest_cycles(frame_stride_, cycle_);
    cp_stride_ = nearest_cycles(cp_stride_, cycle_);
  }
}

void StepClock::set_checkpoint_every(double seconds) {
  checkpoint_every_ = seconds;
  derive();
}

bool StepClock::on_grid(uint64_t n, double every, uint64_t stride) const {
  if (c_.changes == 0) return n % stride == 0;
  if (!(every > 0)) return true;
  if (n == 0) return true;
  const double before = n == c_.anchor_step ? time(n) - c_.dt_previous : time(n) - c_.dt;
  // 1e-9 of a step: a grid point that rounding puts a hair past t^n still falls on step n.
  const double slack = 1e-9 * c_.dt;
  return std::floor((time(n) + slack) / every) > std::floor((before + slack) / every);
}

StepInfo StepClock::info(uint64_t n) const {
  StepInfo s;
  s.n = n;
  s.dt = c_.dt;
  s.t = time(n);
  if (n == c_.anchor_step && c_.dt_previous > 0) s.dt_mid = 0.5 * (c_.dt_previous + c_.dt);
  s.sample = sample(n);
  s.end_only = s.sample && !regular_sample(n);
  return s;
}

bool StepClock::change(uint64_t n, double dt) {
  if (dt == c_.dt) return false;
  const double t = time(n);
  c_.dt_previous = c_.dt;
  c_.dt = dt;
  c_.anchor_step = n;
  c_.anchor_time = t;
  ++c_.changes;
  derive();
  return true;
}

double adapted_dt(double dt, double dt_first, double safety, double limit) {
  const double target = std::min(dt_first, safety * limit);
  if (dt > target * (1 + 1e-3)) return target;
  if (target > 1.1 * dt) return target;
  return dt;
}

}  // namespace shatter
