// BM_MassScaling: the selective mass scaling of the beam (engine/setup/mass_scaling.h) at the
// 0.5 mm fine zone, a stable step of 7e-9 s (650 triangles scaled): every triangle's limit
// (two 6x6 eigenvalue problems) in each round, the bisections of the ones below, the node
// masses summed again. A set-up cost, once per run; items are triangles.
#include <benchmark/benchmark.h>
#include <spdlog/fmt/fmt.h>

#include "engine/setup/builder.h"
#include "engine/setup/mass_scaling.h"
#include "engine/setup/scene.h"

using namespace shatter;

static void BM_MassScaling(benchmark::State& st) {
  static const World base = [] {
    std::vector<std::string> sets;
    for (const char* body : {"top", "pvb", "bottom", "impactor"})
      sets.push_back(fmt::format("bodies.{}.refine.0.size={}", body, 0.0005));
    return build_world(load_scene_file(SHATTER_SOURCE_DIR "/scenes/lg-beam/ANG-FTG.toml", sets));
  }();
  uint32_t scaled = 0;
  for (auto _ : st) {
    st.PauseTiming();
    Model m = base.model;
    st.ResumeTiming();
    scaled = scale_mass(m, 7e-9, 1.0).triangles;
    benchmark::DoNotOptimize(m.nodes.mass.data());
  }
  st.counters["triangles"] = static_cast<double>(base.model.triangles.size());
  st.counters["scaled"] = scaled;
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * base.model.triangles.size()));
}
BENCHMARK(BM_MassScaling)->Unit(benchmark::kMillisecond)->UseRealTime();
