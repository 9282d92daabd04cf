#pragma once
// The run's clock: which step is the last, which steps are series samples, frames and
// checkpoints, and each step's StepInfo, for a time step that may change during the run.
//
// The step in use and the step where it took that value live in State::clock (checkpointed),
// so t^n = anchor_time + (n - anchor_step) dt: with a fixed step (anchor 0) this is n dt, the
// same bits as before the step could change. The strides of the samples, frames and
// checkpoints keep their spacing in time across a change of dt (StepClock::on_grid).
//
// With dt = "auto" (Model::dt_auto) the step follows the current shape: on regular sample
// steps the run asks StepCheck for the smallest current stable limit L of the triangles whose
// cheap bound does not clear dt_first / safety, and
//  - lowers dt to safety L where dt exceeds safety L (by more than 1e-3 of it, so that rounding
//    between the setup's estimate and the current-shape bound cannot move the step);
//  - raises it to min(dt_first, safety L) where that exceeds dt by more than 10 % (a band, so
//    that a shape oscillating around one limit does not change the step every sample).
// Under subcycling (engine/core/subcycling.h; the step is then fixed) the strides of the
// samples, frames and checkpoints are rounded to the nearest whole number of cycles of
// 2^Model::subcycling steps (at least one), and the last step up to a whole cycle.
// The forced sample at the last step does not adapt: a run continued past its end then takes
// the steps of the uninterrupted run.
#include <cstdint>
#include <limits>

#include "engine/core/step.h"
#include "engine/core/world.h"

namespace shatter {

class StepClock {
 public:
  // The clock of a fresh run (anchor 0, Model::dt) or of `state.clock` where it has been set.
  StepClock(const Model& model, const OutputSettings& output, const State& state);
  explicit StepClock(const World& world);

  uint64_t last_step() const { return last_step_; }  // N: the step whose state is t^N >= end
  double dt() const { return c_.dt; }
  const ClockState& state() const { return c_; }
  double time(uint64_t n) const { return c_.anchor_time + static_cast<double>(n - c_.anchor_step) * c_.dt; }
  bool frame(uint64_t n) const { return n == last_step_ || regular_frame(n); }
  bool sample(uint64_t n) const { return frame(n) || regular_sample(n); }
  // A sample or frame by the cadence alone (not because the run ends there).
  bool regular_sample(uint64_t n) const { return on_grid(n, series_every_, series_stride_) || regular_frame(n); }
  bool regular_frame(uint64_t n) const { return frame_stride_ && on_grid(n, frames_every_, frame_stride_); }
  // After step n (the state at t^{n+1}), checkpoint every `checkpoint_every` seconds.
  bool checkpoint(uint64_t n) const { return cp_stride_ && n < last_step_ && on_grid(n + 1, checkpoint_every_, cp_stride_); }
  void set_checkpoint_every(double seconds);
  StepInfo info(uint64_t n) const;

  // dt from step `n` on (the state at t^n); returns false where it is the step in use.
  bool change(uint64_t n, double dt);

 private:
  // Step n is on the grid of `every` seconds: before any change of dt every `stride`-th step
  // (stride = round(every / dt), as the fixed step always counted); after one, the first step
  // at or past each multiple of `every` (a stride in steps would restart at each change).
  bool on_grid(uint64_t n, double every, uint64_t stride) const;
  void derive();

  double end_ = 0, series_every_ = 0, frames_every_ = 0, checkpoint_every_ = 0;
  ClockState c_;
  uint64_t last_step_ = 0, series_stride_ = 1, frame_stride_ = 0, cp_stride_ = 0;
  uint64_t cycle_ = 1;  // subcycling: the strides and the last step are multiples of 2^Model::subcycling
};

// What the auto step asks for after a check that found the smallest current limit `limit`
// (infinity: every triangle cleared dt_first / safety): the new dt, or the current one.
double adapted_dt(double dt, double dt_first, double safety, double limit);

}  // namespace shatter
