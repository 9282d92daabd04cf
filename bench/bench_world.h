#pragma once
// Worlds shared by the benchmarks (built once per process, from the tests' scene builders).
#include <tbb/task_arena.h>

#include <spdlog/fmt/fmt.h>

#include "engine/run/schedule.h"
#include "engine/setup/builder.h"
#include "engine/setup/scene.h"
#include "tests/builders.h"

namespace shatter::bench {

// The beam (scenes/lg-beam/ANG-FTG.toml) with every refinement at the 0.5 mm fine zone, built
// once: the set-up benchmarks' world (BM_MassScaling, BM_AssembledStep).
inline const World& beam_world_05mm() {
  static const World w = [] {
    std::vector<std::string> sets;
    for (const char* body : {"top", "pvb", "bottom", "impactor"})
      sets.push_back(fmt::format("bodies.{}.refine.0.size={}", body, 0.0005));
    return build_world(load_scene_file(SHATTER_SOURCE_DIR "/scenes/lg-beam/ANG-FTG.toml", sets));
  }();
  return w;
}

// A 0.3 m x 0.1 m glass plate with damping, clamped on the left and driven on the right:
// about 2 x (0.3 * 0.1) / (mesh^2) triangles (mesh 1 mm: about 70k).
inline World& plate_world(double mesh) {
  static World small = testing::world_from(testing::plate_scene(
      0.3, 0.1, 0.002, 1.0,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.1]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.3, 0.0]\nmax = [0.3, 0.1]\nvelocity = [1.0, 0.0]\n",
      1.0));
  static World large = testing::world_from(testing::plate_scene(
      0.3, 0.1, 0.001, 1.0,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.1]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.3, 0.0]\nmax = [0.3, 0.1]\nvelocity = [1.0, 0.0]\n",
      1.0));
  return mesh >= 0.002 ? small : large;
}

// The lane request of a benchmark argument: 1, 2, 4 or 8 lanes at most (a width the CPU
// lacks runs the next narrower; systems/lanes/kernels.h).
inline Lanes lanes_of(int64_t arg) {
  return arg == 1 ? Lanes::one : arg == 2 ? Lanes::two : arg == 4 ? Lanes::four : Lanes::eight;
}

inline StepInfo step_info(const World& w, bool sample) {
  StepInfo s;
  s.dt = w.model.dt;
  s.sample = sample;
  return s;
}

}  // namespace shatter::bench
