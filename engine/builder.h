#pragma once
// Scene builder: meshes the bodies, checks the geometry (overlaps, supports, sensors),
// reorders entities for locality, fills the component tables and estimates the time step.
#include "engine/scene.h"
#include "engine/world.h"

namespace shatter {

struct World {
  Model model;
  State state;
};

World build_world(const SceneSpec& spec);

}  // namespace shatter
