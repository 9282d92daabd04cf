#pragma once
// Scene loading and validation. A scene is a TOML file in SI units (design.md section 6).
// Every error names file, line, column and the dotted key, and is raised as SceneError;
// the CLI turns it into exit status 2. Geometric checks that need the mesh (overlaps,
// sensors outside every body) are made by the builder with the same error type.
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/errors.h"

namespace shatter {

using Vec2 = std::array<double, 2>;

struct ShapeSpec {
  enum class Type { rectangle, impactor, polygon, gmsh } type = Type::rectangle;
  Vec2 min{}, max{};                 // rectangle
  Vec2 tip{};                        // impactor: lowest point of the semicircular head
  double width = 0, height = 0, radius = 0;  // impactor: total width and height, head radius
  std::vector<Vec2> points;          // polygon, counter-clockwise or clockwise
  std::string file, group;           // gmsh import: .msh path (resolved) and physical group
};

struct RefineSpec {
  Vec2 min{}, max{};
  double size = 0;
  double transition = 0;  // m: the layer outside the box over which the size grows linearly to
                          // the body's mesh_size (0 in the scene: 3 x mesh_size)
};

// A drawn tensile strength (materials.NAME.fracture.strength; absent: tensile_strength for
// every joint). Weakest link: a joint with flaw share s (m of surface, or m^2 of area) draws
// f = scale (reference / s)^(1/modulus) (-ln U)^(1/modulus), U uniform from (seed, joint).
struct StrengthSpec {
  bool present = false;
  std::string distribution = "weibull";                 // "weibull" | "fixed" (surface joints keep tensile_strength)
  double modulus = 0, scale = 0, reference = 0;
  std::string flaws = "surface";                        // "surface" | "volume"
  // "flawed" (default): every joint may start a crack; "flawless" (surface flaws only): a joint
  // that draws no flaw takes no damage until a crack reaches it (JointState::unreached)
  std::string interior = "flawed";
  uint64_t seed = 1;
  SourcePos pos;
};

struct FractureSpec {
  bool present = false;
  double tensile_strength = 0, shear_strength = 0;      // Pa (shear defaults to tensile)
  double fracture_energy = 0, fracture_energy_shear = 0;  // J/m^2 (shear defaults to mode I)
  double penalty = 0;                                   // Pa (0: crack::default_penalty, 10 E)
  double a = 1.2, b = -1.0, c = 1.0;                    // softening constants (the seed's)
  std::string softening_form = "munjiza";               // "munjiza" | "as_printed"
  std::string energy = "exact";                         // "exact" | "y_geo"
  double pre_peak_share = 0.5;                          // exact: the largest share of G before the peak
  double shear_friction = 0;                            // mu of the shear strength's pressure term
  StrengthSpec strength;
  SourcePos pos;
};

struct MaterialSpec {
  std::string name;
  std::string model;                 // "elastic", "mooney_rivlin" (built); "rigid" (later)
  double density = 0, young = 0, poisson = 0;  // for mooney_rivlin: small-strain equivalents
  double mu1 = 0, mu2 = 0, k1 = 0;               // mooney_rivlin constants, Pa
  std::string idealisation = "plane_stress";
  double damping = 0;                // beta
  double failure_stress = 0;         // 0 = none
  FractureSpec fracture;
  SourcePos pos;
};

struct BodySpec {
  std::string name;
  uint32_t material = 0;             // resolved material id
  double mesh_size = 0;
  uint64_t mesh_seed = 0;            // 0: Gmsh's mesh; N: its interior nodes moved by seed N (engine/setup/mesh_jitter.h)
  bool mesh_delaunay = false;        // mesh_jitter = "delaunay": moved by half their spacing and triangulated anew (mesh_delaunay.h)
  double mesh_altitude_floor = 0.8;  // with mesh_delaunay: no triangle's altitude below this share of Gmsh's smallest
  double mesh_jitter_within = 2.0;   // with mesh_delaunay: only nodes spaced up to this multiple of the smallest move
  Vec2 velocity{0.0, 0.0};
  ShapeSpec shape;
  std::vector<RefineSpec> refine;
  // Residual (tempering) stress of a ply, physics: sigma_xx(zeta) = sigma_m (1 - 3 zeta^2),
  // zeta = 2 (y - y_mid) / t across a rectangle body; 0 = none. Pa, tension at mid-plane.
  double residual_mid_tension = 0;
  SourcePos pos, residual_pos;
};

struct SupportSpec {
  uint32_t body = 0;
  Vec2 min{}, max{};
  bool fix_x = false, fix_y = false;
  bool driven = false;
  bool drive_x = true, drive_y = true;   // the components the velocity prescribes (`directions`)
  Vec2 velocity{0.0, 0.0};
  double until = std::numeric_limits<double>::infinity();
  SourcePos pos;
};

struct SensorSpec {
  std::string name;
  Vec2 point{};
  uint8_t quantities = 0;            // SensorQuantity bits
  SourcePos pos;
};

// A glass/PVB interface: the two bodies' meshes conform along their common boundary and
// joints with the improved Xu-Needleman law are placed there (physics.md section 4).
struct InterfaceSpec {
  uint32_t a = 0, b = 0;            // body ids (as given)
  double normal_strength = 0, shear_strength = 0;  // f_t, f_s, Pa
  double g1c = 0, g2c = 0;          // J/m^2
  double plastic_limit_normal = -1, plastic_limit_shear = -1;  // m, -1 = "auto" (Eqs 27-28)
  double compression_penalty = 0;   // Pa/m, 0 = K_n
  SourcePos pos;
};

// A probe: the contact force on body a from body b (b = kAnyProbeBody: from every other body), or
// the section force of a body: what its part above a height (nodes of reference y >= above)
// receives from the rest, the sum of m (a - g) over those nodes, as the instrumented body of
// a drop weight measures it; with a cutoff, also through a second-order Butterworth low-pass.
struct ProbeSpec {
  enum class Kind { contact_force, section_force } kind = Kind::contact_force;
  std::string name;
  uint32_t a = 0, b = 0;            // contact_force: force on body a from body b (kAnyProbeBody: all others)
  uint32_t body = 0;                // section_force: the body
  double above = 0;                 // section_force: the section's height, m
  double cutoff = 0;                // section_force: low-pass cutoff, Hz (0 = none)
  SourcePos pos;
};

struct ContactPairSpec {
  uint32_t a = 0, b = 0;            // body ids, a <= b
  double normal_penalty = 0;        // Pa, 0 = default (the larger Young's modulus of the two)
  double tangential_penalty = 0;    // Pa (k_t = this / h), 0 = default (10 x normal penalty)
  double friction = -1;             // -1 = default
};

struct ContactSpec {
  bool present = false;
  double normal_penalty = 0, tangential_penalty = 0, friction = 0, buffer = 0;  // defaults (0 = derived)
  bool all = true;
  std::vector<ContactPairSpec> pairs;
  SourcePos pos;
};

struct SceneSpec {
  std::string file;                  // path as given
  std::string text;                  // scene text after overrides
  double end_time = 0;
  bool dt_auto = true;
  double dt = 0;
  double safety = 0.5;
  bool viscous_midpoint = false;     // time.viscous: "lagged" (elastic.h) or "midpoint" (viscous_midpoint.h)
  bool assembled_step = false;       // time.step_bound: "element" (engine/core/timestep.h) or "assembled" (assembled_step.h)
  SourcePos dt_pos;
  int subcycling = 0;                // time.subcycling: the highest level (engine/core/subcycling.h; 0: none)
  double mass_scaling_step = 0;      // time.mass_scaling.stable_step, s (0: no mass scaling)
  double mass_scaling_max = 0.01;    // time.mass_scaling.max_added_mass, fraction of the total mass
  SourcePos mass_scaling_pos;
  // time.stop: the run ends once the named contact probe's force has stayed zero for zero_for
  // seconds after it first rose (the impactor has left); empty: the run goes to end_time.
  std::string stop_probe;
  double stop_zero_for = 0;
  SourcePos stop_pos;
  std::string output_file;
  double series_every = 0, frames_every = 0;
  std::vector<std::string> fields;
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<SupportSpec> supports;
  std::vector<SensorSpec> sensors;
  ContactSpec contact;
  std::vector<ProbeSpec> probes;
  std::vector<InterfaceSpec> interfaces;
  Vec2 gravity{0.0, 0.0};
  std::vector<SourcePos> velocity_pos;  // per body: where its velocity was given
};

// Memory the scene would need, estimated before meshing from the areas of its shapes and
// refinement boxes over their element sizes (an equilateral triangle of side h has area
// 0.433 h^2; cracking bodies cost more per triangle: split nodes and joints).
struct MemoryEstimate {
  double triangles = 0;
  double bytes = 0;
};
MemoryEstimate estimate_memory(const SceneSpec& spec);

// Refuses (SceneError) a scene whose estimate exceeds `limit_bytes` (0: 80 % of this
// machine's physical memory), with the estimate in the message.
void check_memory(const SceneSpec& spec, double limit_bytes = 0);

// Frame fields this build can write (the `output.fields` vocabulary).
const std::vector<std::string>& known_frame_fields();

// Parse and validate. `overrides` are "dotted.key=VALUE" strings (--set), applied before
// validation; VALUE is read as TOML, or as a string when it is not valid TOML.
// Continuing a run (engine/io/checkpoint.h): the first key whose value differs between two scene
// texts, other than what may change when a run is continued (time.end, output.file,
// output.series_every, output.frames_every), as "KEY differs: A in FIRST, B in SECOND" (the
// names given); empty when the physics is the same. Text that does not parse differs at "(scene)".
std::string physics_difference(const std::string& first, const std::string& second,
                               const std::string& first_name = "the first", const std::string& second_name = "the second");

SceneSpec load_scene_text(const std::string& text, const std::string& file,
                          const std::vector<std::string>& overrides = {});

// The dotted paths (as --set takes them: an array element by its index) of every key called
// `name` in a scene text, in document order: `shatter ensemble` sets every "seed".
std::vector<std::string> keys_named(const std::string& text, const std::string& name);
SceneSpec load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace shatter
