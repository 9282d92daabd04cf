// Cost against size, and the production scene.
// BM_PlateScaling: the whole step of a square jointed glass plate (discrete crack joints
// between all triangles, damping, self-contact where joints have broken: none yet, so the
// broadphase runs and no pair is integrated) at a fixed 1 mm mesh, side grown from 2 cm to
// 66 cm: about 1e3, 1e4, 1e5 and 1e6 triangles. Linear cost shows as a constant
// triangle-steps per second.
// BM_BeamStep: the whole step of the laminated beam (scenes/lg-beam/ANG-FTG.toml) at two
// fine-zone sizes (and at 2 mm with every step sampled), advanced to 60 us first (the top ply broken under the impactor, contact
// and interface laws active), as the long runs spend their steps.
#include <benchmark/benchmark.h>
#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <memory>

#include "bench/bench_world.h"
#include "engine/setup/scene.h"

using namespace shatter;

namespace {

// One world at a time (the 1e6 plate holds about 1 GB).
template <class Make>
World& cached(double key, Make make) {
  static std::unique_ptr<World> w;
  static double have = -1;
  if (have != key) {
    w.reset();
    w = std::make_unique<World>(make());
    have = key;
  }
  return *w;
}

World& plate_of(double triangles) {
  return cached(triangles, [&] {
    // A Gmsh frontal mesh of size h holds about 2.3 / h^2 triangles per square metre.
    const double side = std::sqrt(triangles / 2.3e6);
    return testing::world_from(testing::plate_scene(
        side, side, 0.001, 1.0,
        fmt::format("[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, {0}]\nfix = [\"x\", \"y\"]\n"
                    "[[supports]]\nbody = \"plate\"\nmin = [{0}, 0.0]\nmax = [{0}, {0}]\nvelocity = [1.0, 0.0]\n"
                    "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
                    "[contact]\npairs = \"all\"\n",
                    side),
        1.0));
  });
}

World& beam_of(double fine, bool midpoint = false, int subcycling = 0) {
  return cached(1e9 + fine + (midpoint ? 0.5 : 0.0) + 1e3 * subcycling, [&] {
    std::vector<std::string> sets;
    for (const char* body : {"top", "pvb", "bottom", "impactor"})
      sets.push_back(fmt::format("bodies.{}.refine.0.size={}", body, fine));
    if (midpoint) sets.push_back("time.viscous=midpoint");
    if (subcycling) sets.push_back(fmt::format("time.subcycling={}", subcycling));
    World w = build_world(load_scene_file(SHATTER_SOURCE_DIR "/scenes/lg-beam/ANG-FTG.toml", sets));
    testing::advance(w, static_cast<uint64_t>(std::ceil(60e-6 / w.model.dt)), 2, 0);
    return w;
  });
}

void step_throughput(benchmark::State& st, World& w, int threads, bool sample = false, Lanes lanes = Lanes::widest) {
  const Schedule schedule(w.model, static_cast<std::size_t>(threads), lanes);
  tbb::task_arena arena(threads);
  const StepInfo info = bench::step_info(w, sample);
  for (auto _ : st) arena.execute([&] { schedule.step(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(w.model.triangles.size()));
  st.counters["triangles"] = static_cast<double>(w.model.triangles.size());
}

}  // namespace

static void BM_PlateScaling(benchmark::State& st) {
  step_throughput(st, plate_of(static_cast<double>(st.range(0))), static_cast<int>(st.range(1)));
}
BENCHMARK(BM_PlateScaling)
    ->ArgNames({"triangles", "threads"})
    ->Args({1000, 1})->Args({1000, 2})->Args({10000, 1})->Args({10000, 2})
    ->Args({100000, 1})->Args({100000, 2})->Args({1000000, 1})->Args({1000000, 2})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

static void BM_BeamStep(benchmark::State& st) {
  step_throughput(st, beam_of(static_cast<double>(st.range(0)) * 1e-4), static_cast<int>(st.range(1)),
                  st.range(2) != 0);
}
// sample = 1: every step a sample step (the energy, sensor and check work the output needs);
// the difference to sample = 0, over the scene's sample stride, is what sampling costs a run.
BENCHMARK(BM_BeamStep)
    ->ArgNames({"fine_1e-4m", "threads", "sample"})
    ->Args({40, 1, 0})->Args({40, 2, 0})->Args({20, 1, 0})->Args({20, 2, 0})->Args({20, 1, 1})->Args({20, 2, 1})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

// The viscous term's two forms (time.viscous: 0 lagged, 1 midpoint) on the beam at 2 mm after
// 60 us, on 1 and 2 threads: a midpoint step costs its pass after the gather, and takes the
// undamped step; `wall_per_sim` (wall seconds per simulated second: the step's time over its
// dt) is what a run costs.
static void BM_BeamViscous(benchmark::State& st) {
  World& w = beam_of(20 * 1e-4, st.range(0) != 0);
  step_throughput(st, w, static_cast<int>(st.range(1)));
  st.counters["wall_per_sim"] =
      benchmark::Counter(w.model.dt, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BeamViscous)
    ->ArgNames({"midpoint", "threads"})
    ->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

// Subcycling (time.subcycling: 0 none, 3 steps of up to 8 dt; engine/core/subcycling.h) on the beam
// at 2 mm after 60 us, on 1 and 2 threads: an iteration is one whole cycle of 8 steps (steps 8 to
// 15, so that each level is due as often as in a run), the time per step its eighth.
static void BM_BeamSubcycling(benchmark::State& st) {
  World& w = beam_of(20 * 1e-4, false, static_cast<int>(st.range(0)));
  const int threads = static_cast<int>(st.range(1));
  const Schedule schedule(w.model, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  StepInfo info = bench::step_info(w, false);
  for (auto _ : st)
    arena.execute([&] {
      for (uint64_t n = 8; n < 16; ++n) {
        info.n = n;
        schedule.step(w.model, w.state, info);
      }
    });
  st.SetItemsProcessed(st.iterations() * 8 * static_cast<int64_t>(w.model.triangles.size()));
  st.counters["per_step_us"] = benchmark::Counter(8e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_BeamSubcycling)
    ->ArgNames({"subcycling", "threads"})
    ->Args({0, 1})->Args({3, 1})->Args({0, 2})->Args({3, 2})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

// The production fine zone (0.5 mm, 20,058 triangles) after 60 us, on 1 and 2 threads, with
// the lane paths (lanes = 2 or 8: at most 8, the widest the CPU has) and without them
// (lanes = 1, the one-entity reference): the ratios, measured in one run (interleaved), are
// what the lanes and the second thread gain. Building the world steps 60 us first (about half a minute).
static void BM_BeamLanes(benchmark::State& st) {
  step_throughput(st, beam_of(static_cast<double>(st.range(0)) * 1e-4), static_cast<int>(st.range(1)), false,
                  bench::lanes_of(st.range(2)));
}
BENCHMARK(BM_BeamLanes)
    ->ArgNames({"fine_1e-4m", "threads", "lanes"})
    ->Args({5, 1, 1})->Args({5, 1, 2})->Args({5, 1, 8})->Args({5, 2, 1})->Args({5, 2, 2})->Args({5, 2, 8})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);
