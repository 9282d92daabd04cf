#pragma once
// One scene run as the command line does it: overrides, the log file beside the result,
// signals (through the caller's stop flag), checkpoints and resume. Shared by `shatter run`
// and the apps that run scenes (lg-impact), so both behave alike.
#include <atomic>
#include <string>
#include <vector>

#include "engine/run/simulation.h"

namespace shatter {

struct SceneRun {
  std::string scene;
  std::vector<std::string> sets;   // KEY=VALUE overrides, applied in order
  std::string out;                 // result file (empty: the scene's output.file)
  int threads = 1;
  double end_time = -1;            // s; negative: the scene's time.end
  bool quiet = false;
  std::string command_line;
  double checkpoint_every = -1;
  std::string resume;
  const std::atomic<bool>* stop = nullptr;
};

struct SceneRunResult {
  int status = 0;                  // 0 done, 130 stopped by a signal (checkpoint written)
  std::string result;              // the HDF5 result path
  RunResult run;
  double dt = 0;
  std::size_t triangles = 0;
};

// Throws SceneError (bad input) and RuntimeFailure (non-finite state) like the engine.
SceneRunResult run_scene(const SceneRun& request);

std::string utc_now();

}  // namespace shatter
