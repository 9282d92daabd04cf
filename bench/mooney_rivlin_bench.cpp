// Mooney-Rivlin triangles per second at 1 and 2 threads, beside the elastic triangle on the
// same mesh in the same run (plane strain, and plane stress with its thickness Newton).
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "systems/internal_force/elastic.h"
#include "systems/internal_force/mooney_rivlin.h"

using namespace shatter;

namespace {
World& pvb_world(bool plane_stress) {
  auto make = [](const char* id) {
    return testing::world_from(std::string("[time]\nend = 1.0\n[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n"
                                           "damping = 0.5\nidealisation = \"") +
                               id +
                               "\"\n[[bodies]]\nname = \"strip\"\nmaterial = \"pvb\"\nmesh_size = 0.001\n"
                               "shape = { type = \"rectangle\", min = [0.0, 0.0], max = [0.3, 0.1] }\n");
  };
  static World strain = make("plane_strain");
  static World stress = make("plane_stress");
  return plane_stress ? stress : strain;
}
}  // namespace

static void BM_MooneyRivlin(benchmark::State& st) {
  World& w = pvb_world(st.range(1) != 0);
  // A moderate homogeneous stretch, so the plane-stress Newton has work to do.
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) w.state.nodes.x[k] = 1.3 * w.model.nodes.x0[k];
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { mooney_rivlin(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
  st.counters["triangles"] = static_cast<double>(w.model.triangles.size());
}
BENCHMARK(BM_MooneyRivlin)->ArgNames({"threads", "plane_stress"})->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->UseRealTime();

static void BM_ElasticBeside(benchmark::State& st) {
  World& w = bench::plate_world(0.001);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  const uint32_t n = static_cast<uint32_t>(w.model.triangles.size());
  for (auto _ : st) arena.execute([&] { elastic_force(w.model, w.state, info, 0, n); });
  st.SetItemsProcessed(st.iterations() * n);
}
BENCHMARK(BM_ElasticBeside)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// A sample step (energy and the strong-ellipticity count) of the plane-stress strip at a
// stretch inside the build-time elliptic bounds (1.01: the numerical tangent is skipped) and
// outside them (1.3: every triangle runs it), against the plain step above.
static void BM_MooneyRivlinSampled(benchmark::State& st) {
  World& w = pvb_world(true);
  const double stretch = 0.01 * static_cast<double>(st.range(0));
  for (std::size_t k = 0; k < w.model.nodes.size(); ++k) w.state.nodes.x[k] = stretch * w.model.nodes.x0[k];
  const StepInfo info = bench::step_info(w, true);
  mooney_rivlin(w.model, w.state, info);  // warm the thickness stretch
  tbb::task_arena arena(1);
  for (auto _ : st) arena.execute([&] { mooney_rivlin(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
}
BENCHMARK(BM_MooneyRivlinSampled)->ArgName("stretch_percent")->Arg(101)->Arg(130)->UseRealTime();
