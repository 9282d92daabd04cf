// Interface joints (Xu-Needleman) per second at 1 and 2 threads: a 0.3 m glass/PVB pair
// of layers meshed together with a 0.25 mm interface (1200 joints), repeated in a stack.
#include <benchmark/benchmark.h>

#include <spdlog/fmt/fmt.h>

#include "bench/bench_world.h"
#include "systems/joint_law/xu_needleman.h"

using namespace shatter;

namespace {
World& laminate() {
  static World w = [] {
    std::string s = std::string("[time]\nend = 1.0\n") + testing::glass_material() +
                    "[materials.pvb]\nmodel = \"mooney_rivlin\"\ndensity = 1100.0\n";
    for (int layer = 0; layer < 8; ++layer) {
      const double y = layer * 0.004;
      const char* kind = layer % 2 ? "pvb" : "glass";
      s += fmt::format(
          "[[bodies]]\nname = \"l{}\"\nmaterial = \"{}\"\nmesh_size = 0.00025\n"
          "shape = {{ type = \"rectangle\", min = [0.0, {}], max = [0.3, {}] }}\n",
          layer, kind, y, y + 0.004);
      if (layer > 0)
        s += fmt::format(
            "[[interfaces]]\nbetween = [\"l{}\", \"l{}\"]\nnormal_strength = 5e6\nshear_strength = 2e6\n"
            "g1c = 450.0\ng2c = 450.0\n",
            layer - 1, layer);
    }
    World v = testing::world_from(s);
    // A small uniform opening everywhere so that the law does real work.
    for (std::size_t k = 0; k < v.model.nodes.size(); ++k) v.state.nodes.y[k] *= 1.0 + 1e-4;
    return v;
  }();
  return w;
}
}  // namespace

static void BM_XuNeedleman(benchmark::State& st) {
  World& w = laminate();
  tbb::task_arena arena(static_cast<int>(st.range(0)));
  const StepInfo info = bench::step_info(w, false);
  for (auto _ : st) arena.execute([&] { xu_needleman(w.model, w.state, info); });
  st.SetItemsProcessed(st.iterations() * (w.model.xn_end - w.model.xn_begin));
  st.counters["joints"] = static_cast<double>(w.model.xn_end - w.model.xn_begin);
}
BENCHMARK(BM_XuNeedleman)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();
