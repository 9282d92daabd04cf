#pragma once
// The world: a constant Model (what the scene is) and a changing State (where it is now).
// Systems take `const Model&` and `State&`, so a signature says what a system may change.
#include <cstdint>
#include <string>
#include <vector>

#include "components/bodies.h"
#include "components/force_slots.h"
#include "components/materials.h"
#include "components/nodes.h"
#include "components/sensors.h"
#include "components/supports.h"
#include "components/triangles.h"

namespace shatter {

struct OutputSettings {
  std::string file;                // result file (HDF5); the XDMF goes beside it
  double series_every = 0.0;       // s between series samples (0 = every step)
  double frames_every = 0.0;       // s between frames (0 = no frames but the last)
  std::vector<std::string> fields; // frame fields to write
};

struct Model {
  NodeModel nodes;
  TriangleModel triangles;
  Materials materials;
  Bodies bodies;
  Supports supports;
  Sensors sensors;
  Incidence incidence;

  double end_time = 0.0;           // s
  double dt = 0.0;                 // time step in use, s
  double dt_stable = 0.0;          // estimated stable step (no safety factor), s
  double safety = 0.5;             // fraction of dt_stable used when dt = "auto"
  std::string dt_limiter;          // which entity set the estimate, for the log
  OutputSettings output;

  std::string scene_file;          // path as given
  std::string scene_text;          // scene text after overrides (stored in /meta)
  uint32_t elastic_begin = 0, elastic_end = 0;  // triangle range of the elastic model
  bool any_damping = false;
};

// Totals of the energy terms at the last sample, J/m (validation.md section 5).
struct EnergyTotals {
  double kinetic = 0, strain = 0, dissipated_damping = 0, external_work = 0;
};

struct State {
  NodeState nodes;
  NodeSample sample;
  TriangleState triangles;
  SupportState supports;
  ForceSlots slots;
  double time = 0.0;               // t^n, s
  uint64_t step = 0;               // n
  double kinetic0 = 0.0;           // kinetic energy at t = 0, J/m
  EnergyTotals energy;             // filled by the energy system on sample steps
  std::vector<double> sensor_values;  // filled by the sensors system on sample steps
};

// Memory of all component tables, bytes (for `shatter check` and the log).
std::size_t memory_bytes(const Model& model, const State& state);

}  // namespace shatter
