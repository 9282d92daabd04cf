#pragma once
// The world: a constant Model (what the scene is) and a changing State (where it is now).
// Systems take `const Model&` and `State&`, so a signature says what a system may change.
// Beside them the world keeps what no system reads: the setup's report and the run's settings.
#include <cstdint>
#include <string>
#include <vector>

#include "components/bodies.h"
#include "components/contact.h"
#include "components/force_slots.h"
#include "components/joints.h"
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

// What the selective mass scaling added (engine/setup/mass_scaling.h).
struct MassScalingReport {
  double stable_step = 0;        // the step asked for, s (0: no scaling)
  uint32_t triangles = 0;        // triangles given extra inertia
  double added_mass = 0;         // kg per m of thickness
  double total_mass = 0;         // before scaling, kg per m of thickness
  double largest_scale = 1;      // the largest factor on a triangle's density
  int rounds = 0;                // rounds that added mass (then the node masses are summed again)
  bool exceeded = false;         // stopped: the added mass passed the scene's max_added_mass
  std::vector<double> added_by_body;  // kg per m of thickness (n_body)
  std::vector<double> mass_by_body;   // before scaling, kg per m of thickness (n_body)
};

// What the relaxation of a residual stress field did before t = 0 (engine/setup/prestress.h).
struct PrestressReport {
  uint64_t steps = 0;            // relaxation of a residual stress field before t = 0 (prestress.h)
  double first_peak = 0, last_peak = 0;  // kinetic energy peaks of its first and last cycle, J/m
  double residual_stress = 0, field_stress = 0;  // the last peak and the field as stress amplitudes, Pa
  bool converged = false;
  int newton_iterations = 0;     // the static solve before it (static_equilibrium.h)
  uint64_t newton_evaluations = 0;
  double newton_residual = 0;    // its largest free-node force at the end over the start
  double newton_seconds = 0;
  double newton_contact_residual = 0;  // the same by the plain contact force (the ties let go)
  std::size_t newton_ties = 0, newton_released = 0;  // contact ties held, released in tension
  bool newton_converged = false;
  bool newton_used = false;      // false: the relaxation started unrelaxed
  bool from_checkpoint = false;  // not relaxed: the world's state comes from a checkpoint (builder.h)
  bool stopped = false;          // a stop request ended the set-up during the relaxation (builder.h)
};

// Crack joints of one material whose penalty was raised above the material's so that the
// fracture energy stays exact (crack::extents).
struct RaisedPenalty {
  std::size_t joints = 0, raised = 0;  // crack joints of the material, those raised
  std::size_t drawn = 0;               // raised beyond what the material's own strength needs at their length
  double material_penalty = 0;         // the material's penalty, Pa
  double largest = 0;                  // the largest joint penalty, Pa
};

// The assembled mesh's stable step (engine/core/assembled_step.h; dt 0: not asked for).
struct AssembledLimit {
  double dt = 0;            // s
  double undamped = 0;      // 2 / sqrt(lambda_max(M^-1 K)), s
  double element = 0;       // the element bounds' estimate (engine/core/timestep.h), s
  int iterations = 0;       // power iterations in all
  double uncertainty = 0;   // relative change of the eigenvalue over the last iterations
};

// What the setup did and found, for the log, `shatter check` and /meta. No system reads it.
struct SetupReport {
  PrestressReport relax;           // steps 0: no residual stress field
  MassScalingReport mass_scaling;  // time.mass_scaling (stable_step 0: none)
  std::vector<std::string> warnings;  // printed by check and logged by run
  std::string dt_limiter;          // which entity set the step estimate
  std::vector<RaisedPenalty> penalty;  // per material (engine/setup/builder.cpp joint_extents)
  double dt_unraised = 0;          // the stable step with the materials' own penalties (0: none raised), s
  double dt_undrawn = 0;           // the stable step with the penalties the materials' own strengths need
                                   // (0: no drawn strength took more), s
  AssembledLimit assembled;        // time.step_bound = "assembled"
};

// What a run was built from and where it writes: the run and io layers read it, no system does.
struct RunSettings {
  OutputSettings output;
  std::string scene_file;          // path as given
  std::string scene_text;          // scene text after overrides (stored in /meta and the checkpoint)
};

struct Model {
  NodeModel nodes;
  TriangleModel triangles;
  Materials materials;
  Bodies bodies;
  Supports supports;
  Sensors sensors;
  CrackLaws crack;
  ContactLaws contact;
  double gravity_x = 0, gravity_y = 0;  // body force per unit mass, m/s^2
  JointModel joints;
  Incidence incidence;
  uint32_t joint_slot_base = 0;    // slot of joint j's node k is joint_slot_base + 4 j + k (i0, i1, j0, j1)
  uint32_t crack_begin = 0, crack_end = 0;  // joint range of the discrete crack law
  uint32_t xn_begin = 0, xn_end = 0;        // joint range of the Xu-Needleman law (material = interface id)
  InterfaceLaws interfaces;

  double end_time = 0.0;           // s
  double dt = 0.0;                 // time step in use, s
  double dt_stable = 0.0;          // estimated stable step (no safety factor), s
  double safety = 0.5;             // fraction of dt_stable used when dt = "auto"
  bool dt_auto = true;             // dt = "auto": the run follows the current shape (engine/run/clock.h)
  // time.subcycling: the highest level (steps of up to 2^subcycling dt; 0: none). The levels are
  // in nodes.level, triangles.level and joints.level (engine/core/subcycling.h).
  int subcycling = 0;
  // dt = "auto" held at the estimate because of subcycling: the step check then allows the auto
  // step's 1e-3 of rounding between the estimate and the current-shape bound (engine/run/clock.h).
  bool dt_held = false;
  // time.stop: the contact probe whose release ends the run (UINT32_MAX: none), and how long its
  // force must stay zero after it first rose, s (engine/run/simulation.cpp)
  uint32_t stop_probe = UINT32_MAX;
  double stop_zero_for = 0.0;
  uint32_t elastic_begin = 0, elastic_end = 0;  // triangle range of the elastic model
  uint32_t mr_begin = 0, mr_end = 0;            // triangle range of the Mooney-Rivlin model
  bool any_tearing = false;                     // some material has a failure stress
  bool any_damping = false;
};

// Totals of the energy terms at the last sample, J/m (validation.md section 5).
struct EnergyTotals {
  double kinetic = 0, strain = 0, dissipated_damping = 0, external_work = 0;
  double joint_stored = 0, dissipated_fracture = 0;
  double contact = 0, dissipated_friction = 0, gravity_work = 0;
  uint64_t unstable_elements = 0;
};

// Fracture events, appended serially in joint id order by the fracture update.
struct FractureEvents {
  std::vector<double> time, x, y;       // break time (s) and joint midpoint (m)
  std::vector<uint32_t> joint, body;    // which joint, of which body
  std::vector<double> first_break;      // per body: first break time, s (NaN = none yet)
  uint64_t broken = 0;                  // joints broken so far
  std::vector<double> tear_time, tear_x, tear_y;  // tearing events: time (s), centroid (m)
  std::vector<uint32_t> tear_triangle, tear_body;
  uint64_t dead = 0;                    // torn elements so far
  std::vector<uint32_t> tri_broken;     // per triangle: broken joints around it (n_tri)
};

// The time step in use and where it last changed (engine/run/clock.h): t^n = anchor_time +
// (n - anchor_step) dt. With dt = "auto" the run's step check changes it as the elements
// deform; a fixed dt never changes. Part of the checkpoint.
struct ClockState {
  double dt = 0;                   // s; 0 before the run sets it from Model::dt
  double dt_previous = 0;          // the step before anchor_step, s (0: none, the first step)
  uint64_t anchor_step = 0;        // the step where dt took its value
  double anchor_time = 0;          // t at anchor_step, s
  uint64_t changes = 0;            // how often dt changed
};

struct State {
  NodeState nodes;
  NodeSample sample;
  TriangleState triangles;
  JointState joints;
  InterfaceState iface;
  ContactState contact;
  FractureEvents events;
  SupportState supports;
  ForceSlots slots;
  double time = 0.0;               // t^n, s
  uint64_t step = 0;               // n
  ClockState clock;
  double kinetic0 = 0.0;           // kinetic energy at t = 0, J/m
  double energy0 = 0.0;            // stored energy at t = 0 (a residual stress field), J/m
  EnergyTotals energy;             // filled by the energy system on sample steps
  std::vector<double> sensor_values;  // filled by the sensors system on sample steps
  // The section probes' low-pass memory (systems/sensors/sensors.h): per section the last two
  // inputs and outputs of force_x, then of force_y, and the last sample's time (9 per section;
  // NaN before the first sample).
  std::vector<double> section_filter;
  // time.stop's watch of its probe: the first and the last sample time with a force on it, and
  // the sample time the run ended at, s (NaN until then; 3 entries where the scene has
  // time.stop, else none).
  std::vector<double> release;
};

// What the setup builds (engine/setup/builder.h) and the run steps (engine/run/simulation.h).
struct World {
  Model model;
  State state;
  SetupReport report;
  RunSettings settings;
};

}  // namespace shatter
