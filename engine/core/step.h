#pragma once
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shatter {

// How a loop with a lane path (systems/lanes/) takes its entities: W at a time wherever they
// are in the common case, the widest W the CPU runs (the default), at most 8 or 4, or 2; or
// one at a time (the reference that tests compare against, and the benchmarks' baseline).
// The results are bitwise the same in every case. The run layer chooses (engine/run/schedule.h);
// a step's StepInfo does not carry it.
enum class Lanes : uint8_t { widest, eight, four, two, one };

// What one step is: time t^n, the step size, the step number, and whether the sample
// systems run (series, sensors, frames) at this step.
struct StepInfo {
  double t = 0;
  double dt = 0;                // t^{n+1} - t^n: the position update's step
  // t^{n+1/2} - t^{n-1/2}, the velocity update's step in the variable-step central difference:
  // (dt^{n-1} + dt^n) / 2 on the first step after a change of dt, else 0, meaning dt.
  double dt_mid = 0;
  uint64_t n = 0;
  bool sample = false;
  // A sample taken only because the run ends at this step, off the cadence: a run continued
  // past this end leaves its output out (engine/io/checkpoint.h), so no state that later
  // samples build on (the section probes' filters) may advance on it.
  bool end_only = false;
  // Subcycling (time.subcycling, engine/core/subcycling.h): the entities a call takes advance
  // every 2^level steps, so their velocity update and the work they account for span 2^level dt
  // (span()); the positions still move every step by dt. 0 outside subcycling.
  uint8_t level = 0;
  double span() const { return level ? std::ldexp(dt, level) : dt; }
  double velocity_dt() const { return dt_mid > 0 ? dt_mid : span(); }
  // Step n of a fixed step dt (t = n dt): what tests, benchmarks and the setup's own loops
  // step with; a run takes each step's StepInfo from its clock (engine/run/clock.h), which
  // gives these same values while dt has not changed.
  static StepInfo fixed(double dt, uint64_t n = 0, bool sample = false) {
    StepInfo i;
    i.t = static_cast<double>(n) * dt;
    i.dt = dt;
    i.n = n;
    i.sample = sample;
    return i;
  }
};

// A run of consecutive entities [begin, end).
struct Run {
  uint32_t begin = 0, end = 0;
};

// Which part of its entities a system's call takes (engine/core/parts.h): count 0, the whole
// range as a parallel loop of its own (the default); else, on the calling thread, the runs
// given (the entities the schedule's part `index` owns), or without runs part `index` of
// `count` equal contiguous parts.
struct Part {
  std::size_t index = 0, count = 0;
  const std::vector<Run>* runs = nullptr;
  // Shared among the parts: they take blocks of the range off this counter until none is left
  // (the systems without owned runs, last in the force phase, so that a thread done early
  // with its own part takes more of them). An index counter, never a sum of doubles.
  std::atomic<std::size_t>* next = nullptr;
  bool whole() const { return count == 0; }
};

// Grain sizes of the parallel loops, fixed so that partitioning, and with it every
// deterministic reduction, is the same for any thread count.
inline constexpr std::size_t kTriangleGrain = 1024;
inline constexpr std::size_t kNodeGrain = 2048;
inline constexpr std::size_t kReduceGrain = 4096;

}  // namespace shatter
