// BM_MassScaling: the selective mass scaling of the beam (engine/setup/mass_scaling.h) at the
// 0.5 mm fine zone, a stable step of 7e-9 s (650 triangles scaled): every triangle's limit
// (two 6x6 eigenvalue problems) in each round, the bisections of the ones below, the node
// masses summed again. A set-up cost, once per run; items are triangles.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "engine/setup/mass_scaling.h"

using namespace shatter;

static void BM_MassScaling(benchmark::State& st) {
  const World& base = bench::beam_world_05mm();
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
