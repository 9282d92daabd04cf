#pragma once
// Checkpoints: the complete State (every column of engine/core/state_columns.h, bit for bit) with
// the scene text it belongs to and the result file's extent at that moment, written to a
// temporary file and renamed, so that a checkpoint on disk is always whole.
#include <cstdint>
#include <string>

#include "engine/core/world.h"

namespace shatter {

struct CheckpointInfo {
  uint64_t series_samples = 0;   // samples in the result file when it was written
  uint64_t frames = 0;           // frames in the result file
  std::string result_file;       // the result file it continues
  // Written at the end of a run: its last sample and frame were taken only because the run
  // ended there. The reader leaves them out of series_samples and frames, so that the run
  // continued to a later end writes the series and frames of the uninterrupted run.
  bool end_sample = false, end_frame = false;
  double checkpoint_every = 0;   // s: the cadence of the run that wrote it (a continued run keeps it)
};

// What a checkpoint says about the run it belongs to, read without building it: enough for
// `shatter run --resume CP` alone to continue that run.
struct CheckpointSource {
  std::string scene_text;        // the scene after its overrides
  std::string scene_file;        // where it was read from (relative mesh files are found beside it)
  std::string result_file;       // the result it continues, found as written or beside the checkpoint
  double checkpoint_every = 0;
};
CheckpointSource read_checkpoint_source(const std::string& path);

void write_checkpoint(const std::string& path, const World& world, const CheckpointInfo& info);

// Reads into `state` (built from the same scene); throws SceneError when the checkpoint is of
// another mesh or time step, std::runtime_error when it is unreadable. That the scene is the
// same in its physics is checked above this layer (engine/setup/continuation.h).
CheckpointInfo read_checkpoint(const std::string& path, const Model& model, State& state);

}  // namespace shatter
