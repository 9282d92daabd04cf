// The gather's layout (performance.md, "Where a step of the beam goes": the gather is 15-18 % of
// the beam's step). BM_GatherLayout sums every node's slots on the beam (scenes/lg-beam/ANG-FTG.toml
// at 1 mm, the model as built: no contact pairs yet) three ways, in the same order, so with the
// same bits (checked):
//   layout 0: the engine's gather_nodes (systems/gather/gather.cpp): a slot's fx and fy in two
//             arrays at the slot's place;
//   layout 1: fx and fy of a slot side by side in one array (one cache line per slot, not two);
//   layout 2: the slots renumbered in the nodes' order, side by side (the gather streams; what the
//             writers would then scatter is not in this figure).
// The figures bound what a new slot layout could give the gather alone; the writers' side is
// measured by nothing here.
#include <benchmark/benchmark.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "bench/bench_world.h"
#include "systems/gather/gather.h"

using namespace shatter;

namespace {

struct GatherCase {
  World world;
  std::vector<double> interleaved;  // layout 1: slot s at 2 s, 2 s + 1
  std::vector<double> streamed;     // layout 2: the i-th incidence entry at 2 i, 2 i + 1
  std::vector<double> fx, fy;       // the engine's sums, to compare with
};

GatherCase& gather_case() {
  static GatherCase c = [] {
    std::vector<std::string> sets;
    for (const char* body : {"top", "pvb", "bottom", "impactor"})
      sets.push_back(fmt::format("bodies.{}.refine.0.size={}", body, 0.001));
    GatherCase g{build_world(load_scene_file(SHATTER_SOURCE_DIR "/scenes/lg-beam/ANG-FTG.toml", sets)), {}, {}, {}, {}};
    State& s = g.world.state;
    // Distinct values in every slot, so that a sum in another order or of another slot shows.
    for (std::size_t i = 0; i < s.slots.fx.size(); ++i) {
      s.slots.fx[i] = 1.0 + 1e-3 * static_cast<double>(i % 977) / 7.0;
      s.slots.fy[i] = -2.0 + 1e-3 * static_cast<double>(i % 991) / 3.0;
    }
    g.interleaved.resize(2 * s.slots.fx.size());
    for (std::size_t i = 0; i < s.slots.fx.size(); ++i) g.interleaved[2 * i] = s.slots.fx[i], g.interleaved[2 * i + 1] = s.slots.fy[i];
    const auto& inc = g.world.model.incidence;
    g.streamed.resize(2 * inc.slots.size());
    for (std::size_t i = 0; i < inc.slots.size(); ++i)
      g.streamed[2 * i] = s.slots.fx[inc.slots[i]], g.streamed[2 * i + 1] = s.slots.fy[inc.slots[i]];
    gather_nodes(g.world.model, s, 0, g.world.model.nodes.size());
    g.fx = s.nodes.fx, g.fy = s.nodes.fy;
    return g;
  }();
  return c;
}

void gather_interleaved(const GatherCase& g, double* fx, double* fy) {
  const auto& inc = g.world.model.incidence;
  const uint32_t* off = inc.offsets.data();
  const uint32_t* slot = inc.slots.data();
  const double* f = g.interleaved.data();
  for (std::size_t k = 0; k + 1 < inc.offsets.size(); ++k) {
    double sx = 0, sy = 0;
    for (uint32_t i = off[k]; i < off[k + 1]; ++i) sx += f[2 * slot[i]], sy += f[2 * slot[i] + 1];
    fx[k] = sx, fy[k] = sy;
  }
}

void gather_streamed(const GatherCase& g, double* fx, double* fy) {
  const uint32_t* off = g.world.model.incidence.offsets.data();
  const double* f = g.streamed.data();
  for (std::size_t k = 0; k + 1 < g.world.model.incidence.offsets.size(); ++k) {
    double sx = 0, sy = 0;
    for (uint32_t i = off[k]; i < off[k + 1]; ++i) sx += f[2 * i], sy += f[2 * i + 1];
    fx[k] = sx, fy[k] = sy;
  }
}

}  // namespace

static void BM_GatherLayout(benchmark::State& st) {
  GatherCase& g = gather_case();
  State& s = g.world.state;
  const std::size_t n = g.world.model.nodes.size();
  std::vector<double> fx(n), fy(n);
  for (auto _ : st) {
    if (st.range(0) == 0) {
      gather_nodes(g.world.model, s, 0, n);
      benchmark::DoNotOptimize(s.nodes.fx.data());
    } else {
      (st.range(0) == 1 ? gather_interleaved : gather_streamed)(g, fx.data(), fy.data());
      benchmark::DoNotOptimize(fx.data());
    }
    benchmark::ClobberMemory();
  }
  if (st.range(0) != 0 && (std::memcmp(fx.data(), g.fx.data(), n * sizeof(double)) != 0 ||
                           std::memcmp(fy.data(), g.fy.data(), n * sizeof(double)) != 0))
    st.SkipWithError("the layout's sums differ from the engine's");
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(n));
  st.counters["slots"] = static_cast<double>(g.world.model.incidence.slots.size());
}
BENCHMARK(BM_GatherLayout)->ArgNames({"layout"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
