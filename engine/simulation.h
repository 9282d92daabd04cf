#pragma once
// The run loop: steps the schedule inside a task_arena of the requested thread count,
// samples series and frames at their intervals, checks the state for non-finite values
// at every sample, and writes the result.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/builder.h"
#include "engine/output.h"

namespace spdlog { class logger; }

namespace shatter {

// A failure of the run itself (non-finite state): exit status 1 in the CLI.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  int threads = 1;
  bool quiet = true;
  std::string output;          // result path; empty = no file (tests, benchmarks)
  RunMeta meta;
};

struct RunResult {
  uint64_t steps = 0;
  double wall_seconds = 0;
};

// Step numbers that are series samples and frames for the model's intervals.
struct SampleClock {
  uint64_t last_step = 0;      // N: the step whose state is t^N >= end
  uint64_t series_stride = 1;
  uint64_t frame_stride = 0;   // 0 = only the last step
  explicit SampleClock(const Model& m);
  bool frame(uint64_t n) const { return n == last_step || (frame_stride && n % frame_stride == 0); }
  bool sample(uint64_t n) const { return frame(n) || n % series_stride == 0; }
};

RunResult run_simulation(World& world, const RunOptions& options, spdlog::logger* log);

}  // namespace shatter
