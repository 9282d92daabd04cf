#include "engine/setup/continuation.h"

#include "engine/setup/scene.h"

namespace shatter {

CheckpointInfo resume_checkpoint(const std::string& path, World& w) {
  const CheckpointSource source = read_checkpoint_source(path);
  if (const std::string d = physics_difference(source.scene_text, w.settings.scene_text, "the checkpoint", "this run");
      !d.empty())
    throw SceneError(SourcePos{path, 0, 0}, "--resume",
                     "the checkpoint belongs to another scene: " + d +
                         " (only time.end and the output's file and cadence may change when a run is continued)");
  return read_checkpoint(path, w.model, w.state);
}

}  // namespace shatter
