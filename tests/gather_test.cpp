// System gather (systems/gather/gather.h) against its definition: each node's force is the
// sum of the slots its triangles and joints own for it, in ascending slot order. The oracle
// walks the owners (triangle t's corner c owns slot 3t + c; joint j's node k owns
// joint_slot_base + 4j + k) instead of the incidence list, so it checks the list too; the sum
// is bitwise the oracle's on 1 and 2 threads, and the total force is the total of the slots.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <random>
#include <utility>

#include "systems/gather/gather.h"
#include "tests/builders.h"

namespace shatter {
namespace {

TEST(Gather, SumsEachNodesOwnSlotsInAscendingOrder) {
  const std::string extra = "[materials.glass.fracture]\ntensile_strength = 45e6\nfracture_energy = 10.0\n";
  World w = testing::world_from(testing::plate_scene(0.05, 0.02, 0.002, 1e-6, extra));
  const Model& M = w.model;
  ASSERT_GT(M.joints.size(), 800u);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto* v : {&w.state.slots.fx, &w.state.slots.fy})
    for (double& f : *v) f = u(rng) * std::pow(10.0, 6 * u(rng));  // magnitudes over 12 decades
  // The owners' slots of every node, ascending.
  std::vector<std::vector<uint32_t>> owned(M.nodes.size());
  const auto& T = M.triangles;
  for (uint32_t t = 0; t < T.size(); ++t) {
    owned[T.n0[t]].push_back(3 * t);
    owned[T.n1[t]].push_back(3 * t + 1);
    owned[T.n2[t]].push_back(3 * t + 2);
  }
  const auto& J = M.joints;
  for (uint32_t j = 0; j < J.size(); ++j) {
    const uint32_t b = M.joint_slot_base + 4 * j;
    for (auto [n, k] : {std::pair{J.i0[j], 0u}, {J.i1[j], 1u}, {J.j0[j], 2u}, {J.j1[j], 3u}}) owned[n].push_back(b + k);
  }
  std::vector<double> ex(M.nodes.size()), ey(M.nodes.size());
  double total_slots = 0, total_nodes = 0;
  for (std::size_t k = 0; k < owned.size(); ++k) {
    std::sort(owned[k].begin(), owned[k].end());
    for (uint32_t s : owned[k]) {
      ex[k] += w.state.slots.fx[s];
      ey[k] += w.state.slots.fy[s];
    }
  }
  for (double f : w.state.slots.fx) total_slots += std::abs(f);
  for (int threads : {1, 2}) {
    tbb::task_arena(threads).execute([&] { gather_forces(M, w.state); });
    EXPECT_TRUE(w.state.nodes.fx == ex) << threads << " threads";
    EXPECT_TRUE(w.state.nodes.fy == ey) << threads << " threads";
  }
  // Every slot belongs to one node: the incidence list holds each once.
  std::vector<int> seen(w.state.slots.fx.size(), 0);
  for (uint32_t s : M.incidence.slots) ++seen[s];
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
  for (double f : ex) total_nodes += f;
  double sum_slots = 0;
  for (double f : w.state.slots.fx) sum_slots += f;
  EXPECT_NEAR(total_nodes, sum_slots, 1e-12 * total_slots);  // rounding of sums of 1e5 terms
}

}  // namespace
}  // namespace shatter
