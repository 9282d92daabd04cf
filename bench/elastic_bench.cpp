// Elastic internal force: triangles per second at 1 and 2 threads, two mesh sizes.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "systems/internal_force/elastic.h"

using namespace shatter;

static void BM_ElasticForce(benchmark::State& st) {
  World& w = bench::plate_world(st.range(1) / 1e4);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  const uint32_t n = static_cast<uint32_t>(w.model.triangles.size());
  for (auto _ : st) arena.execute([&] { elastic_force(w.model, w.state, info, 0, n); });
  st.SetItemsProcessed(st.iterations() * n);
  st.counters["triangles"] = n;
}
BENCHMARK(BM_ElasticForce)->ArgNames({"threads", "mesh_1e-4m"})->Args({1, 20})->Args({2, 20})->Args({1, 10})->Args({2, 10})->UseRealTime();

// The lane paths (2, 4, 8 lanes) against the one-triangle path, the same plate (1 mm), one
// thread: the ratios are what the lanes gain.
static void BM_ElasticLanes(benchmark::State& st) {
  World& w = bench::plate_world(10 / 1e4);
  tbb::task_arena arena(1);
  const StepInfo info = bench::step_info(w, false);
  const uint32_t n = static_cast<uint32_t>(w.model.triangles.size());
  const Lanes lanes = bench::lanes_of(st.range(0));
  for (auto _ : st) arena.execute([&] { elastic_force(w.model, w.state, info, 0, n, lanes); });
  st.SetItemsProcessed(st.iterations() * n);
}
BENCHMARK(BM_ElasticLanes)->ArgName("lanes")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->UseRealTime();
