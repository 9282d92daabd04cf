// Gather and integrator: nodes per second at 1 and 2 threads.
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "systems/gather/gather.h"
#include "systems/integrator/central_difference.h"

using namespace shatter;

static void BM_Gather(benchmark::State& st) {
  World& w = bench::plate_world(0.001);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  for (auto _ : st) arena.execute([&] { gather_forces(w.model, w.state); });
  st.SetItemsProcessed(st.iterations() * w.model.nodes.size());
}
BENCHMARK(BM_Gather)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

static void BM_CentralDifference(benchmark::State& st) {
  World& w = bench::plate_world(0.001);
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  std::fill(w.state.nodes.fx.begin(), w.state.nodes.fx.end(), 0.0);
  std::fill(w.state.nodes.fy.begin(), w.state.nodes.fy.end(), 0.0);
  for (auto _ : st) arena.execute([&] { central_difference(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.nodes.size());
}
BENCHMARK(BM_CentralDifference)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// The lane paths (at most 2, 4 or 8 lanes) against one node at a time, the same plate, one
// thread: the ratios are what the lanes gain.
static void BM_CentralDifferenceLanes(benchmark::State& st) {
  World& w = bench::plate_world(0.001);
  const StepInfo info = bench::step_info(w, false);
  const Lanes lanes = bench::lanes_of(st.range(0));
  std::fill(w.state.nodes.fx.begin(), w.state.nodes.fx.end(), 0.0);
  std::fill(w.state.nodes.fy.begin(), w.state.nodes.fy.end(), 0.0);
  for (auto _ : st) central_difference_nodes(w.model, w.state, info, lanes, 0, w.model.nodes.size());
  st.SetItemsProcessed(st.iterations() * w.model.nodes.size());
}
BENCHMARK(BM_CentralDifferenceLanes)->ArgName("lanes")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->UseRealTime();
