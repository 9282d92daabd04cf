#pragma once
// Continuing a run from a checkpoint: the checkpoint's scene and this run's must agree in
// everything but time.end and the output's file and cadence (physics_difference); then the
// state is read (engine/io/checkpoint.h).
#include <string>

#include "engine/core/world.h"
#include "engine/io/checkpoint.h"

namespace shatter {

// Throws SceneError naming the first key that differs, with both values.
CheckpointInfo resume_checkpoint(const std::string& path, World& world);

}  // namespace shatter
