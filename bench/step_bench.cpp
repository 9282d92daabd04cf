// The whole step (schedule of the elastic scene): triangle-steps per second at 1 and 2
// threads, without and with sampling.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"

using namespace shatter;

static void BM_WholeStep(benchmark::State& st) {
  World& w = bench::plate_world(st.range(1) / 1e4);
  const Schedule schedule(w.model);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, st.range(2) != 0);
  for (auto _ : st) arena.execute([&] { schedule.step(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
  st.counters["triangles"] = static_cast<double>(w.model.triangles.size());
}
BENCHMARK(BM_WholeStep)
    ->ArgNames({"threads", "mesh_1e-4m", "sample"})
    ->Args({1, 20, 0})->Args({2, 20, 0})->Args({1, 10, 0})->Args({2, 10, 0})->Args({1, 10, 1})->Args({2, 10, 1})
    ->UseRealTime();
