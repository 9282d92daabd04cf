#pragma once
// The run loop: steps the schedule inside a task_arena of the requested thread count,
// samples series and frames at their intervals, checks the state for non-finite values
// at every sample, and writes the result.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/core/world.h"
#include "engine/io/checkpoint.h"
#include "engine/run/clock.h"
#include "engine/io/output.h"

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
  double checkpoint_every = 0;  // s; 0 = none (else also one at the end, to continue the run later)
  std::string checkpoint;      // checkpoint path (default: OUT.checkpoint.h5)
  const std::atomic<bool>* stop = nullptr;  // set by a signal handler: checkpoint and stop
  uint64_t stop_after_step = std::numeric_limits<uint64_t>::max();  // tests: stop as if signalled
  const CheckpointInfo* resume = nullptr;   // continue the result file of this checkpoint
};

struct RunResult {
  uint64_t steps = 0;
  double wall_seconds = 0;
  uint64_t dt_changes = 0;     // changes of the auto step in this run (engine/run/clock.h)
  bool stopped = false;        // stopped on request, after writing a checkpoint
  bool released = false;       // ended by time.stop (its probe released) before the end time
  double released_at = std::numeric_limits<double>::quiet_NaN();  // when, s
  std::string checkpoint;      // the last checkpoint written
};

std::string default_checkpoint_path(const std::string& result);

RunResult run_simulation(World& world, const RunOptions& options, spdlog::logger* log);

}  // namespace shatter
