// pvb-uniaxial: uniaxial tension of a PVB strip to a given stretch (the seed's calibration,
// its Fig. 3), for both 2D idealisations. Writes the nominal stress-stretch curves, simulated
// and closed form, as CSV and HDF5; tools/plot_pvb_uniaxial.py draws them.
//
// The strip (20 mm x 2 mm) is held on its left edge in x (and at one corner in y) and pulled
// on its right edge in x only, so it contracts freely. The nominal stress is the axial force
// over the reference height, the force being the volume average of sigma_xx A / L (exact for
// any equilibrium state of a bar). The closed form solves sigma_yy = 0 for the lateral stretch.
#include <CLI/CLI.hpp>
#include <spdlog/fmt/fmt.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/setup/builder.h"
#include "engine/io/hdf5_file.h"
#include "engine/run/schedule.h"
#include "engine/setup/scene.h"
#include "engine/run/simulation.h"
#include "engine/core/timestep.h"
#include "systems/internal_force/mooney_rivlin.h"

using namespace shatter;

namespace {

constexpr double kL = 0.02, kH = 0.002;

std::string scene(const std::string& idealisation, double stretch, double speed, double mesh) {
  return fmt::format(
      "[time]\nend = {end}\nsafety = 0.2\n"
      "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\nmu1 = 5.212e6\nmu2 = -3.264e6\nk1 = 20e6\n"
      "idealisation = \"{id}\"\ndamping = 0.5\n"
      "[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = {mesh}\n"
      "shape = {{ type = \"rectangle\", min = [0.0, 0.0], max = [{L}, {H}] }}\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, {H}]\nfix = [\"x\"]\n"
      "[[supports]]\nbody = \"strip\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.0]\nfix = [\"y\"]\n"
      "[[supports]]\nbody = \"strip\"\nmin = [{L}, 0.0]\nmax = [{L}, {H}]\nvelocity = [{v}, 0.0]\ndirections = [\"x\"]\n",
      fmt::arg("end", (stretch - 1) * kL / speed), fmt::arg("id", idealisation), fmt::arg("mesh", mesh),
      fmt::arg("L", kL), fmt::arg("H", kH), fmt::arg("v", speed));
}

// Closed-form nominal stress of homogeneous uniaxial tension (NaN where no state exists):
// F = diag(l, q, 1) in plane strain, diag(l, q, q) in plane stress (which is 3D uniaxial
// tension), q from sigma_yy = 0 by bisection around the incompressible value.
double closed_form(double l, bool plane_stress) {
  const mr::Params p{5.212e6, -3.264e6, 20e6, plane_stress};
  double s[3], s33, w;
  auto syy = [&](double q) {
    const double f[4] = {l, 0, 0, q};
    mr::stress_at(p, f, plane_stress ? q : 1.0, s, s33, w);
    return s[1];
  };
  const double q0 = plane_stress ? 1 / std::sqrt(l) : 1 / l;
  double lo = 0.9 * q0, hi = 1.6 * q0, q = q0;
  if (!(syy(lo) < 0 && syy(hi) > 0)) return NAN;
  for (int i = 0; i < 200; ++i) {
    q = 0.5 * (lo + hi);
    (syy(q) > 0 ? hi : lo) = q;
  }
  syy(q);
  return q * (plane_stress ? q : 1.0) * s[0];  // J sigma_xx / l with J = l q q3
}

struct Curve {
  std::vector<double> stretch, simulated, closed, unstable;
  std::string stopped;  // why the run ended early, if it did
};

Curve run(const std::string& idealisation, double stretch, double speed, double mesh, int threads) {
  World w = build_world(load_scene_text(scene(idealisation, stretch, speed, mesh), "pvb-uniaxial"));
  const Schedule schedule(w.model);
  tbb::task_arena arena(threads);
  const StepClock clock(w);
  const uint64_t every = std::max<uint64_t>(1, clock.last_step() / 200);
  Curve c;
  const bool ps = idealisation == "plane_stress";
  arena.execute([&] {
    for (uint64_t n = 0; n <= clock.last_step(); ++n) {
      StepInfo info = StepInfo::fixed(w.model.dt, n, n % every == 0 || n == clock.last_step());
      schedule.step(w.model, w.state, info);
      w.state.step = n + 1;
      if (!info.sample) continue;
      const auto& T = w.model.triangles;
      const auto& X = w.state.sample;
      double force_len = 0;
      for (uint32_t t = 0; t < T.size(); ++t) {
        const double a2 = (X.x[T.n1[t]] - X.x[T.n0[t]]) * (X.y[T.n2[t]] - X.y[T.n0[t]]) -
                          (X.x[T.n2[t]] - X.x[T.n0[t]]) * (X.y[T.n1[t]] - X.y[T.n0[t]]);
        force_len += w.state.triangles.sxx[t] * 0.5 * a2 * w.state.triangles.stretch3[t];
      }
      const double l = 1 + speed * info.t / kL;
      c.stretch.push_back(l);
      c.simulated.push_back(force_len / (l * kL) / kH);
      c.closed.push_back(closed_form(l, ps));
      c.unstable.push_back(static_cast<double>(w.state.energy.unstable_elements));
      if (!std::isfinite(c.simulated.back())) {
        c.stopped = fmt::format("non-finite state at stretch {:.3f}", l);
        return;
      }
      if (const std::string why = check_current_step(w.model, w.state); !why.empty()) {
        c.stopped = fmt::format("stopped at stretch {:.3f}: {}", l, why);
        return;
      }
    }
  });
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pvb-uniaxial: uniaxial tension of a Mooney-Rivlin PVB strip (seed Fig. 3)"};
  std::string out = "results/pvb-uniaxial";
  double stretch = 3.0, speed = 1.0, mesh = 0.0005;
  int threads = 1;
  app.add_option("-o,--out-dir", out, "output folder");
  app.add_option("--stretch", stretch, "final stretch")->check(CLI::Range(1.01, 10.0));
  app.add_option("--speed", speed, "pulling speed, m/s")->check(CLI::PositiveNumber);
  app.add_option("--mesh", mesh, "mesh size, m")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out);
    const std::string csv = out + "/pvb-uniaxial.csv", h5 = out + "/pvb-uniaxial.h5";
    std::ofstream f(csv);
    f << "idealisation,stretch,nominal_stress_simulated_Pa,nominal_stress_closed_form_Pa,unstable_elements\n";
    H5File file = H5File::create(h5);
    for (const std::string id : {"plane_strain", "plane_stress"}) {
      const Curve c = run(id, stretch, speed, mesh, threads);
      for (std::size_t i = 0; i < c.stretch.size(); ++i)
        f << fmt::format("{},{:.6f},{:.6g},{:.6g},{}\n", id, c.stretch[i], c.simulated[i], c.closed[i], c.unstable[i]);
      const hsize_t n = c.stretch.size();
      file.write("/" + id + "/stretch", c.stretch, {n}, "1");
      file.write("/" + id + "/nominal_stress_simulated", c.simulated, {n}, "Pa");
      file.write("/" + id + "/nominal_stress_closed_form", c.closed, {n}, "Pa");
      file.write("/" + id + "/unstable_elements", c.unstable, {n}, "1");
      file.attr("/" + id, "stopped", c.stopped.empty() ? std::string("reached the final stretch") : c.stopped);
      double worst = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(c.closed[i]) && c.unstable[i] == 0 && c.stretch[i] > 1.05)
          worst = std::max(worst, std::abs(c.simulated[i] / c.closed[i] - 1));
      std::printf("%s: %zu samples to stretch %.3f; largest deviation from the closed form while stable: %.2f %%%s%s\n",
                  id.c_str(), c.stretch.size(), c.stretch.empty() ? 1.0 : c.stretch.back(), 100 * worst,
                  c.stopped.empty() ? "" : "; ", c.stopped.c_str());
    }
    // The closed forms on the whole range, whether or not the simulation got there.
    std::vector<double> l, pe, ps;
    std::ofstream g(out + "/pvb-uniaxial-closed-form.csv");
    g << "stretch,plane_strain_Pa,plane_stress_Pa\n";
    for (int i = 0; i <= 200; ++i) {
      l.push_back(1 + (stretch - 1) * i / 200.0);
      pe.push_back(closed_form(l.back(), false));
      ps.push_back(closed_form(l.back(), true));
      g << fmt::format("{:.6f},{:.6g},{:.6g}\n", l.back(), pe.back(), ps.back());
    }
    file.write("/closed_form/stretch", l, {l.size()}, "1");
    file.write("/closed_form/plane_strain", pe, {l.size()}, "Pa");
    file.write("/closed_form/plane_stress", ps, {l.size()}, "Pa");
    std::printf("wrote %s and %s\n", csv.c_str(), h5.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pvb-uniaxial: %s\n", e.what());
    return 1;
  }
  return 0;
}
