// The whole step (schedule of the elastic scene): triangle-steps per second at 1 and 2
// threads, without and with sampling.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "systems/gather/gather.h"
#include "systems/integrator/central_difference.h"
#include "systems/internal_force/elastic.h"
#include "systems/supports/supports.h"

using namespace shatter;

static void BM_WholeStep(benchmark::State& st) {
  World& w = bench::plate_world(st.range(1) / 1e4);
  const Schedule schedule(w.model, static_cast<std::size_t>(st.range(0)));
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

// Only the effects a scene calls for: the elastic scene stepped by the schedule against the
// same four systems called directly (elastic force, gather, integrator, supports). The
// ratio of the two is what the unused systems cost the elastic scene (target: within 2 %).
static void BM_ElasticStepDirect(benchmark::State& st) {
  World& w = bench::plate_world(st.range(1) / 1e4);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st)
    arena.execute([&] {
      elastic_force(w.model, w.state, info, w.model.elastic_begin, w.model.elastic_end);
      gather_forces(w.model, w.state);
      central_difference(w.model, w.state, info);
      apply_supports(w.model, w.state, info);
    });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
}
BENCHMARK(BM_ElasticStepDirect)
    ->ArgNames({"threads", "mesh_1e-4m"})
    ->Args({1, 20})->Args({2, 20})->Args({1, 10})->Args({2, 10})
    ->UseRealTime();
