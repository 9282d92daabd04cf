// Discrete crack joints per second at 1 and 2 threads, and the whole step on a jointed
// glass plate of about 20k triangles (intact joints, as before the first crack).
#include <benchmark/benchmark.h>

#include "bench/bench_world.h"
#include "systems/joint_law/discrete_crack.h"

using namespace shatter;

namespace {
World& jointed_world() {
  static World w = testing::world_from(testing::plate_scene(
      0.2, 0.05, 0.001, 1.0,
      "[[supports]]\nbody = \"plate\"\nmin = [0.0, 0.0]\nmax = [0.0, 0.05]\nfix = [\"x\", \"y\"]\n"
      "[[supports]]\nbody = \"plate\"\nmin = [0.2, 0.0]\nmax = [0.2, 0.05]\nvelocity = [1.0, 0.0]\n"
      "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n",
      1.0));
  return w;
}
}  // namespace

static void BM_DiscreteCrack(benchmark::State& st) {
  World& w = jointed_world();
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { discrete_crack(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.joints.size());
  st.counters["joints"] = static_cast<double>(w.model.joints.size());
}
BENCHMARK(BM_DiscreteCrack)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// The lane paths (2, 4, 8 lanes) against the one-joint path, the same plate, one thread.
static void BM_DiscreteCrackLanes(benchmark::State& st) {
  World& w = jointed_world();
  tbb::task_arena arena(1);
  const StepInfo info = bench::step_info(w, false);
  const Lanes lanes = bench::lanes_of(st.range(0));
  for (auto _ : st) arena.execute([&] { discrete_crack(w.model, w.state, info, lanes); });
  st.SetItemsProcessed(st.iterations() * w.model.joints.size());
}
BENCHMARK(BM_DiscreteCrackLanes)->ArgName("lanes")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->UseRealTime();

// The Coulomb term (shear_friction 0.9 on the same plate, one thread): arg 1 the lanes (which
// take it since this round), arg 0 every joint one at a time (the path it had before).
static void BM_DiscreteCrackCoulomb(benchmark::State& st) {
  static World w = [] {
    World v = jointed_world();
    for (double& m : v.model.crack.shear_friction) m = 0.9;
    return v;
  }();
  tbb::task_arena arena(1);
  const StepInfo info = bench::step_info(w, false);
  const Lanes lanes = st.range(0) ? Lanes::widest : Lanes::one;
  for (auto _ : st) arena.execute([&] { discrete_crack(w.model, w.state, info, lanes); });
  st.SetItemsProcessed(st.iterations() * w.model.joints.size());
}
BENCHMARK(BM_DiscreteCrackCoulomb)->ArgName("lanes")->Arg(0)->Arg(1)->UseRealTime();

static void BM_JointedWholeStep(benchmark::State& st) {
  World& w = jointed_world();
  const Schedule schedule(w.model, static_cast<std::size_t>(st.range(0)));
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { schedule.step(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
  st.counters["triangles"] = static_cast<double>(w.model.triangles.size());
  st.counters["joints"] = static_cast<double>(w.model.joints.size());
}
BENCHMARK(BM_JointedWholeStep)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// Damaged joints, one thread: the plate above with its nodes moved at random by up to the
// peak opening, evaluated once so that a good share of the points is past a peak; then every
// evaluation takes those joints one at a time, with damage that no longer grows (a cracked
// plate between load changes). `damaged` counts the joints with a damaged point.
static void BM_DiscreteCrackDamaged(benchmark::State& st) {
  static World w = [] {
    World v = jointed_world();
    uint64_t r = 12345;
    auto u = [&r] {  // a fixed sequence in [-1, 1)
      r = r * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(r >> 11) * 0x1p-52 - 1.0;
    };
    const double op = v.model.joints.o_p[0];
    for (std::size_t k = 0; k < v.state.nodes.x.size(); ++k) {
      v.state.nodes.x[k] += op * u();
      v.state.nodes.y[k] += op * u();
    }
    discrete_crack(v.model, v.state, bench::step_info(v, false));
    return v;
  }();
  tbb::task_arena arena(1);
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { discrete_crack(w.model, w.state, info); });
  std::size_t damaged = 0;
  for (std::size_t j = 0; j < w.model.joints.size(); ++j)
    damaged += !w.state.joints.broken[j] && (w.state.joints.dmax0[j] > 0 || w.state.joints.dmax1[j] > 0 || w.state.joints.dmax2[j] > 0);
  st.SetItemsProcessed(st.iterations() * w.model.joints.size());
  st.counters["damaged"] = static_cast<double>(damaged);
}
BENCHMARK(BM_DiscreteCrackDamaged)->UseRealTime();
