#pragma once
// Scene builder: meshes the bodies, checks the geometry (overlaps, supports, sensors),
// reorders entities for locality, fills the component tables and estimates the time step.
#include "engine/setup/scene.h"
#include "engine/core/world.h"

namespace shatter {

World build_world(const SceneSpec& spec);

}  // namespace shatter
