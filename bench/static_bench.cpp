// The static Newton solve (engine/setup/static_equilibrium.h): unknowns per second of a whole solve,
// a glass plate hanging under gravity from its top edge, from rest.
#include <benchmark/benchmark.h>

#include <tbb/task_arena.h>

#include "engine/setup/static_equilibrium.h"
#include "tests/builders.h"

using namespace shatter;

static void BM_StaticSolve(benchmark::State& st) {
  const double mesh = 1e-4 * static_cast<double>(st.range(1));
  World w = testing::world_from(testing::plate_scene(
      0.3, 0.1, mesh, 1.0,
      "[gravity]\nacceleration = [0.0, -1.0e4]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.1]\nmax = [0.3, 0.1]\nfix = [\"x\", \"y\"]\n"));
  const State rest = w.state;
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  StaticReport rep;
  for (auto _ : st) {
    st.PauseTiming();
    w.state = rest;
    st.ResumeTiming();
    arena.execute([&] { rep = solve_static_equilibrium(w.model, w.state); });
  }
  if (!rep.converged) st.SkipWithError("the solve did not converge");
  st.counters["unknowns"] = static_cast<double>(rep.unknowns);
  st.counters["newton_steps"] = rep.iterations;
  st.counters["evaluations"] = static_cast<double>(rep.evaluations);
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(rep.unknowns));
}
BENCHMARK(BM_StaticSolve)->ArgNames({"threads", "mesh_1e-4m"})->Args({1, 40})->Args({2, 40})->Args({1, 20})->Args({2, 20})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
