// Contact: NBS time per element for N = 1e3 .. 1e6 boxes (linear cost), contact pairs per
// second, and the whole step on a fragmented mesh (every joint broken, all pairs active).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>

#include "bench/bench_world.h"
#include "systems/contact_broadphase/nbs.h"
#include "systems/contact_force/potential.h"

using namespace shatter;

static void BM_NbsSearch(benchmark::State& st) {
  const std::size_t n = static_cast<std::size_t>(st.range(0));
  std::mt19937_64 rng(7);
  // Boxes of 1 to 2 units on a grid of pitch 2: a mesh-like density at any N.
  const std::size_t side = static_cast<std::size_t>(std::sqrt(static_cast<double>(n))) + 1;
  std::uniform_real_distribution<double> jitter(0.0, 0.5), size(1.0, 2.0);
  std::vector<double> x0(n), x1(n), y0(n), y1(n);
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = 2.0 * (i % side) + jitter(rng);
    y0[i] = 2.0 * (i / side) + jitter(rng);
    x1[i] = x0[i] + size(rng);
    y1[i] = y0[i] + size(rng);
  }
  std::size_t pairs = 0;
  for (auto _ : st) pairs = nbs_candidates(x0, x1, y0, y1, 0.25).size();
  st.SetItemsProcessed(st.iterations() * n);
  st.counters["ns_per_element"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.counters["pairs"] = static_cast<double>(pairs);
}
BENCHMARK(BM_NbsSearch)->Arg(1000)->Arg(3000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// A graded set like the beam's: N boxes of 0.5-1 units in a fine zone, beside N/10 boxes of
// 10-20 units around it (the coarse parts): the time per box, fine and coarse together.
static void BM_NbsSearchGraded(benchmark::State& st) {
  const std::size_t n = static_cast<std::size_t>(st.range(0));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x0, x1, y0, y1;
  const double side = std::sqrt(static_cast<double>(n));
  auto add = [&](double xa, double ya, double s) {
    x0.push_back(xa);
    y0.push_back(ya);
    x1.push_back(xa + s);
    y1.push_back(ya + s);
  };
  for (std::size_t i = 0; i < n; ++i) add(side * u(rng), side * u(rng), 0.5 + 0.5 * u(rng));
  for (std::size_t i = 0; i < n / 10; ++i) add(side * (1.0 + 9.0 * u(rng)), side * 3.0 * u(rng), 10.0 + 10.0 * u(rng));
  std::size_t pairs = 0;
  for (auto _ : st) pairs = nbs_candidates(x0, x1, y0, y1, 0.25).size();
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(x0.size()));
  st.counters["pairs"] = static_cast<double>(pairs);
}
BENCHMARK(BM_NbsSearchGraded)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

namespace {
// A glass plate whose every joint is broken: a fragmented mesh with self-contact everywhere.
World& fragmented_world() {
  static World w = [] {
    World v = testing::world_from(testing::plate_scene(
        0.1, 0.05, 0.001, 1.0,
        "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n"
        "[contact]\npairs = \"all\"\nfriction = 0.2\n"));
    std::fill(v.state.joints.broken.begin(), v.state.joints.broken.end(), 1);
    std::fill(v.state.events.tri_broken.begin(), v.state.events.tri_broken.end(), 3);
    // Squeeze it slightly so that neighbouring fragments overlap.
    for (std::size_t k = 0; k < v.model.nodes.size(); ++k) v.state.nodes.x[k] *= 0.9999;
    v.state.contact.refresh = true;
    StepInfo info = StepInfo::fixed(v.model.dt);
    nbs_broadphase(v.model, v.state, info);
    return v;
  }();
  return w;
}
}  // namespace

static void BM_PotentialContact(benchmark::State& st) {
  World& w = fragmented_world();
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { potential_contact(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.state.contact.a.size());
  st.counters["pairs"] = static_cast<double>(w.state.contact.a.size());
}
BENCHMARK(BM_PotentialContact)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

static void BM_FragmentedWholeStep(benchmark::State& st) {
  World& w = fragmented_world();
  const Schedule schedule(w.model, static_cast<std::size_t>(st.range(0)));
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { schedule.step(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * w.model.triangles.size());
  st.counters["triangles"] = static_cast<double>(w.model.triangles.size());
  st.counters["pairs"] = static_cast<double>(w.state.contact.a.size());
}
BENCHMARK(BM_FragmentedWholeStep)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// The pair force on pairs whose boxes overlap, as late in the beam (a cracked ply's neighbours
// across a broken joint moved off or pressed in by 10^-10 to 10^-2 of their size, turned a little,
// and fragments at random offsets): path 0 the engine's pair force (the outside-edge skip), path 1
// every edge through the clip (its oracle). The separating-axis test tried on 2026-12-24 was
// measured here too (docs/performance.md, "Tried and not kept").
static void BM_ContactNearPairs(benchmark::State& st) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::array<double, 12>> pairs;
  while (pairs.size() < 4096) {
    std::array<double, 12> p{};
    double* px = p.data();
    double* py = p.data() + 6;
    const double size = 1e-3, ax = 0.4 * u(rng), ay = 0.4 * u(rng);
    px[0] = ax, py[0] = ay;
    px[1] = ax + size * (1 + 0.3 * u(rng)), py[1] = ay + size * 0.3 * u(rng);
    px[2] = ax + size * (0.5 + 0.3 * u(rng)), py[2] = ay + size * (0.8 + 0.3 * u(rng));
    const double ex = px[1] - px[0], ey = py[1] - py[0], el = std::hypot(ex, ey);
    const double gap = std::pow(10.0, -10 + 8 * (0.5 + 0.5 * u(rng))) * (u(rng) < 0 ? -1 : 1), th = 0.002 * u(rng);
    const double mx = 0.5 * (px[0] + px[1]), my = 0.5 * (py[0] + py[1]);
    const double q[3][2] = {{px[1], py[1]}, {px[0], py[0]}, {mx + size * 0.3 * u(rng), my - size * (0.8 + 0.3 * u(rng))}};
    for (int k = 0; k < 3; ++k) {
      const double rx = q[k][0] - mx, ry = q[k][1] - my;
      px[3 + k] = mx + std::cos(th) * rx - std::sin(th) * ry + gap * size * ey / el;
      py[3 + k] = my + std::sin(th) * rx + std::cos(th) * ry - gap * size * ex / el;
    }
    if (!boxes_apart(px, py)) pairs.push_back(p);
  }
  const bool oracle = st.range(0) == 1;
  double fx[6], fy[6], sum = 0;
  for (auto _ : st) {
    for (const auto& p : pairs)
      sum += oracle ? pair_normal_force_every_edge(p.data(), p.data() + 6, 1e10, fx, fy)
                    : pair_normal_force(p.data(), p.data() + 6, 1e10, fx, fy);
    benchmark::DoNotOptimize(sum);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(pairs.size()));
}
BENCHMARK(BM_ContactNearPairs)->ArgName("path")->Arg(0)->Arg(1);
