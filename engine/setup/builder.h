#pragma once
// Scene builder: meshes the bodies, checks the geometry (overlaps, supports, sensors),
// reorders entities for locality, fills the component tables and estimates the time step.
#include <vector>

#include "engine/core/world.h"
#include "engine/setup/mesher.h"
#include "engine/setup/scene.h"
#include "engine/setup/setup_watch.h"

namespace shatter {

// Where the state at t = 0 comes from. `relaxed`: the scene's, with a residual stress field
// relaxed to its static equilibrium (engine/setup/prestress.h). `checkpoint`: a checkpoint the
// caller reads next (engine/setup/continuation.h) holds it, so the relaxation (the static
// solve of the tempered plies included) is left out: every state column it would set is
// overwritten by the checkpoint's, and the relaxed run's check that the field alone damages no
// joint was made when the checkpoint's run was built. The report says so (relax.from_checkpoint).
enum class StartState { relaxed, checkpoint };

// How the set-up runs: where its state at t = 0 comes from, and what a caller sees of the
// relaxation and how it stops it (engine/setup/setup_watch.h). Stopped, the world comes back
// with report.relax.stopped and is not to be run.
struct SetupOptions {
  StartState start = StartState::relaxed;
  SetupWatch watch;
  int threads = 1;  // the relaxation's steps on this many threads (the run's; the same bits on any)
};

World build_world(const SceneSpec& spec, const SetupOptions& options = {});

// The same from meshes given as tables, one per body in the scene's order (no Gmsh: what tests
// and benchmarks on made meshes use); the bodies' shapes still place supports and sensors.
World build_world(const SceneSpec& spec, std::vector<RawMesh> meshes, const SetupOptions& options = {});

// Where crack joints took a penalty above their material's to keep the fracture energy exact:
// a line per such material and the stable step the materials' own penalties would give
// (empty: none raised).
std::string penalty_summary(const World& w);

// time.step_bound = "assembled": the measured step against the element bounds' (empty: not asked for).
std::string step_bound_summary(const World& w);
// The materials whose damping the viscous_midpoint system takes (empty: none).
std::string viscous_summary(const World& w);

// Gmsh's meshes of the scene's bodies, as build_world(spec) takes them.
std::vector<RawMesh> mesh_scene(const SceneSpec& spec);

}  // namespace shatter
