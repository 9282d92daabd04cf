#include "tests/builders.h"

#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <cstring>
#include <filesystem>

#include <spdlog/fmt/fmt.h>

#include "engine/run/schedule.h"
#include "engine/setup/mesher.h"
#include "engine/setup/scene.h"
#include "engine/core/state_columns.h"
#include "engine/run/clock.h"
#include "engine/run/simulation.h"
#include "engine/setup/continuation.h"

namespace shatter::testing {

std::string glass_material(const std::string& name, double damping, const std::string& idealisation) {
  return fmt::format(
      "[materials.{}]\nmodel = \"elastic\"\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
      "idealisation = \"{}\"\ndamping = {:.17g}\n",
      name, idealisation, damping);
}

std::string plate_scene(double width, double height, double mesh_size, double end_time, const std::string& extra,
                        double damping, const std::string& idealisation) {
  return fmt::format("[time]\nend = {:.17g}\n\n", end_time) + glass_material("glass", damping, idealisation) +
         fmt::format(
             "\n[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = {:.17g}\n"
             "shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{:.17g}, {:.17g}] }}\n",
             mesh_size, width, height) +
         extra;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("shatter_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string disc_body(const std::string& name, double cx, double cy, double r, double vx, double vy, double mesh) {
  std::string pts;
  for (int i = 0; i < 48; ++i)
    pts += fmt::format("{}[{:.12g}, {:.12g}]", i ? ", " : "", cx + r * std::cos(2 * M_PI * i / 48), cy + r * std::sin(2 * M_PI * i / 48));
  return fmt::format(
      "[[bodies]]\nname = \"{}\"\nmaterial = \"glass\"\nmesh_size = {}\nvelocity = [{}, {}]\n"
      "shape = {{ type = \"polygon\", points = [{}] }}\n",
      name, mesh, vx, vy, pts);
}

std::string contact_header(double end, const std::string& extra_material) {
  return fmt::format("[time]\nend = {}\n[output]\nseries_every = 1e-7\n", end) + glass_material() + extra_material;
}

World world_from(const std::string& scene_text) { return build_world(load_scene_text(scene_text, "test.toml")); }

RawMesh gmsh_plate(double w, double h, double size) {
  const SceneSpec s = load_scene_text(plate_scene(w, h, size, 1e-6), "plate.toml");
  GmshSession g;
  return mesh_body(g, s.bodies[0]);
}

RawMesh grid_mesh(double x0, double y0, double w, double h, int nx, int ny) {
  RawMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.x.push_back(x0 + w * i / nx);
      m.y.push_back(y0 + h * j / ny);
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0)
        m.tri.insert(m.tri.end(), {a, b, c, a, c, d});
      else
        m.tri.insert(m.tri.end(), {a, b, d, b, c, d});
    }
  return m;
}

World world_from_tables(const std::string& scene_text, std::vector<RawMesh> meshes) {
  return build_world(load_scene_text(scene_text, "test.toml"), std::move(meshes));
}

void advance(World& world, uint64_t steps, int threads, uint64_t sample_every,
             const std::function<void(const World&, double t)>& on_sample) {
  const Schedule schedule(world.model, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    for (uint64_t i = 0; i < steps; ++i) {
      StepInfo info = StepInfo::fixed(world.model.dt, world.state.step, sample_every > 0 && world.state.step % sample_every == 0);
      schedule.step(world.model, world.state, info);
      world.state.step = info.n + 1;
      if (info.sample && on_sample) on_sample(world, info.t);
    }
  });
}

double energy_growth(World& world, uint64_t steps, uint64_t sample_every) {
  double e1 = -1, worst = 0;
  advance(world, steps, 1, sample_every, [&](const World& wd, double) {
    const auto& E = wd.state.energy;
    const double e = E.kinetic + E.strain + E.joint_stored;
    if (!std::isfinite(e)) {
      worst = INFINITY;
      return;
    }
    if (e1 < 0 && wd.state.step > 1) e1 = e;
    if (e1 > 0) worst = std::max(worst, e / e1);
  });
  return worst;
}

std::vector<std::pair<std::string, std::vector<unsigned char>>> state_bytes(State& s) {
  std::vector<std::pair<std::string, std::vector<unsigned char>>> out;
  visit_state(s, [&](const std::string& name, auto& v) {
    std::vector<unsigned char> b;
    if constexpr (requires { v.data(); v.size(); }) {
      b.resize(v.size() * sizeof(v[0]));
      if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    } else {
      b.resize(sizeof v);
      std::memcpy(b.data(), &v, sizeof v);
    }
    out.emplace_back(name, std::move(b));
  });
  return out;
}

std::vector<std::string> differing_columns(State& a, State& b) {
  const auto ca = state_bytes(a), cb = state_bytes(b);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < ca.size() && i < cb.size(); ++i)
    if (ca[i].second != cb[i].second) out.push_back(ca[i].first);
  if (ca.size() != cb.size()) out.push_back("(the number of columns)");
  return out;
}

double energy_balance(const State& s) {
  const EnergyTotals& e = s.energy;
  return (s.kinetic0 + s.energy0 + e.external_work + e.gravity_work) -
         (e.kinetic + e.strain + e.dissipated_damping + e.joint_stored + e.dissipated_fracture + e.contact +
          e.dissipated_friction);
}

World ran(const std::string& scene_text, int threads, const std::string& output) {
  World w = world_from(scene_text);
  RunOptions o;
  o.threads = threads;
  o.output = output;
  run_simulation(w, o, nullptr);
  return w;
}

World resumed_at_half(const std::string& scene_text, int before, int after, const std::string& stem) {
  const std::string out = temp_path(stem + ".h5"), cp = temp_path(stem + ".checkpoint.h5");
  World first = world_from(scene_text);
  RunOptions h;
  h.threads = before;
  h.output = out;
  h.checkpoint = cp;
  h.stop_after_step = StepClock(first).last_step() / 2;
  if (!run_simulation(first, h, nullptr).stopped) throw std::runtime_error("resumed_at_half: the first half did not stop");
  World second = world_from(scene_text);
  const CheckpointInfo info = resume_checkpoint(cp, second);
  RunOptions r;
  r.threads = after;
  r.output = out;
  r.resume = &info;
  run_simulation(second, r, nullptr);
  return second;
}

std::string jointed_damped_plate(const std::string& bound, const std::string& viscous) {
  std::string s = plate_scene(0.04, 0.02, 0.003, 1.0,
                              "[[bodies.refine]]\nmin = [0.0, 0.0]\nmax = [0.01, 0.02]\nsize = 0.0008\n", 1.0);
  s.insert(s.find("\n[[bodies]]"),
           "[materials.glass.fracture]\ntensile_strength = 1e10\nfracture_energy = 10.0\nenergy = \"y_geo\"\n");
  s.insert(s.find("end = 1") + 8, "safety = 1.0\nstep_bound = \"" + bound + "\"\nviscous = \"" + viscous + "\"\n");
  return s;
}

void shake(World& w) {
  std::mt19937_64 g(7);
  for (std::size_t i = 0; i < w.state.nodes.vx.size(); ++i) {
    w.state.nodes.vx[i] = 1e-3 * (static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5);
    w.state.nodes.vy[i] = 1e-3 * (static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5);
  }
}

double abs_energy_growth(World& w, uint64_t steps, uint64_t sample_every) {
  double first = -1, worst = 0;
  advance(w, steps, 1, sample_every, [&](const World& wd, double) {
    const auto& E = wd.state.energy;
    const double e = std::abs(E.kinetic) + E.strain + E.joint_stored;
    if (first < 0) first = e;
    worst = std::isfinite(e) ? std::max(worst, e / first) : INFINITY;
  });
  return worst;
}

std::string fracture_interface_scene(double pvb_top) {
  const std::string top = fmt::format("{}", pvb_top);
  return std::string("[time]\nend = 1.6e-5\n") +
         "[materials.glass]\ndensity = 2500.0\nyoung = 70.0e9\npoisson = 0.2\n"
         "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
         "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
         "[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nmesh_size = 0.001\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.03, 0.015] }\n"
         "[[bodies]]\nname = \"pvb\"\nmaterial = \"pvb\"\nmesh_size = 0.001\n"
         "shape = { type = \"rectangle\", min = [0.0, 0.015], max = [0.03, " + top + "] }\n"
         "[[interfaces]]\nbetween = [\"plate\", \"pvb\"]\nnormal_strength = 5e6\nshear_strength = 2e6\ng1c = 450.0\n"
         "g2c = 450.0\n"
         "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.03, 0.0]\nvelocity = [0.0, -10.0]\n"
         "[[supports]]\nbody = \"pvb\"\nmin = [0.0, " + top + "]\nmax = [0.03, " + top + "]\nvelocity = [0.0, 10.0]\n"
         "[contact]\npairs = \"all\"\nfriction = 0.2\n";
}

}  // namespace shatter::testing
