#pragma once
// Programmatic scene builders shared by tests and benchmarks.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/setup/builder.h"

namespace shatter::testing {

// Glass of seed Table 1 (E 70 GPa, nu 0.2, rho 2500) as a [materials.NAME] table.
std::string glass_material(const std::string& name = "glass", double damping = 0.0,
                           const std::string& idealisation = "plane_stress");

// A scene with one rectangular glass body "plate" and the given extra TOML appended.
std::string plate_scene(double width, double height, double mesh_size, double end_time, const std::string& extra = "",
                        double damping = 0.0, const std::string& idealisation = "plane_stress");

World world_from(const std::string& scene_text);

// A structured mesh of the rectangle [x0, x0 + w] x [y0, y0 + h]: nx by ny cells, each split
// into two triangles along alternating diagonals. With world_from_tables, a world whose mesh
// is given as tables (build_world(spec, meshes)): no Gmsh, one mesh per body in scene order.
RawMesh grid_mesh(double x0, double y0, double w, double h, int nx, int ny);
// Gmsh's mesh of plate_scene's plate (w by h, element size `size`), as the builder receives it.
RawMesh gmsh_plate(double w, double h, double size);
World world_from_tables(const std::string& scene_text, std::vector<RawMesh> meshes);

// A glass disc as a 48-gon [[bodies]] table (material "glass"), with its velocity.
std::string disc_body(const std::string& name, double cx, double cy, double r, double vx, double vy, double mesh);
// [time] to `end`, series every 0.1 us, the glass material and any extra material tables.
std::string contact_header(double end, const std::string& extra_material = "");

// A file in the temporary directory whose name carries this process's id, so that suites
// running at the same time (or a sanitizer build beside the normal one) never share files.
std::string temp_path(const std::string& name);

// Step the world's schedule `steps` times on `threads` threads; every `sample_every`
// steps the sample systems run and `on_sample` is called after the step.
void advance(World& world, uint64_t steps, int threads, uint64_t sample_every,
             const std::function<void(const World&, double t)>& on_sample = {});

// Largest E_kin + E_strain + E_joint over `steps` (sampled every `sample_every`), relative to
// the energy at the first sample after step 1; infinity once it is not finite. A run past its
// stable step grows without bound; a stable one without input never exceeds its start.
double energy_growth(World& world, uint64_t steps, uint64_t sample_every);

// The energy balance at the last sample: energy in (the start's kinetic and stored energy, the
// external and gravity work) less energy held and dissipated (J/m); zero but for round-off and
// the scheme's error.
double energy_balance(const State& s);

// Every State column (engine/core/state_columns.h) by name, with its bytes; and the names of
// the columns in which two states differ (the determinism and resume tests' comparison).
std::vector<std::pair<std::string, std::vector<unsigned char>>> state_bytes(State& s);
std::vector<std::string> differing_columns(State& a, State& b);

// The scene run to its end on `threads` threads (no result file unless `output` is given).
World ran(const std::string& scene_text, int threads, const std::string& output = "");
// The scene run on `before` threads to half its steps with a checkpoint (files named from
// `stem` in the temporary directory), then rebuilt, resumed from it and run to the end on
// `after` threads: the world as it ends.
World resumed_at_half(const std::string& scene_text, int before, int after, const std::string& stem);

// A 40 x 20 mm glass plate, 3 mm mesh refined to 0.8 mm over its left quarter, jointed (joints
// that never break: 10 GPa, Y-Geo's softening so the penalty is the material's), damped
// (beta = 1), safety 1, with the given step bound and form of the viscous term (the assembled
// step's and the midpoint damping's stability tests).
std::string jointed_damped_plate(const std::string& bound, const std::string& viscous = "lagged");

// Velocities with every mode in them (1 mm/s, a fixed seed).
void shake(World& w);

// The largest |kinetic| + strain + joint energy over its value after the first step, over
// `steps` steps (sampled every `sample_every`). The kinetic energy is taken in absolute value:
// from the half-step velocities, an alternating mode that grows makes it negative.
double abs_energy_growth(World& w, uint64_t steps, uint64_t sample_every = 100);

// A 30 x 15 mm glass plate that fractures, a Mooney-Rivlin layer above it to y = `pvb_top` on
// an interface, both pulled apart by supports, with contact and friction, to 16 us (the
// determinism tests' scene: every kind of State column moves).
std::string fracture_interface_scene(double pvb_top = 0.0165);

}  // namespace shatter::testing
