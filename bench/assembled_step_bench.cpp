// BM_AssembledStep: the stable step measured on the assembled mesh (engine/core/assembled_step.h,
// time.step_bound = "assembled") of the beam at the 0.5 mm fine zone: the assembly of K and C
// and the power iterations. A set-up cost, once per run, to weigh against the steps it saves
// (1.269x fewer at 0.5 mm); items are triangles. Counters: the measured step over the element
// bounds', and the power iterations.
#include <benchmark/benchmark.h>

#include "engine/core/assembled_step.h"
#include "bench/bench_world.h"

using namespace shatter;

static void BM_AssembledStep(benchmark::State& st) {
  const World& base = bench::beam_world_05mm();
  AssembledLimit a;
  for (auto _ : st) {
    a = assembled_limit(base.model);
    // The address, not a.dt: DoNotOptimize on a double lvalue (its "+m,r" constraint) left a.dt
    // unwritten with this compiler and library.
    benchmark::DoNotOptimize(&a);
  }
  const double gain = a.dt / base.model.dt_stable;
  st.counters["gain"] = gain;
  st.counters["dt_ns"] = a.dt * 1e9;
  st.counters["iterations"] = a.iterations;
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * base.model.triangles.size()));
}
BENCHMARK(BM_AssembledStep)->Unit(benchmark::kMillisecond)->UseRealTime();
