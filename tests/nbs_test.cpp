// System contact_broadphase (NBS, systems/contact_broadphase/nbs.h): the candidate pairs
// against a brute-force search on random and graded box sets, and the travel check that
// decides when to search again.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/core/step.h"
#include "systems/contact_broadphase/nbs.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {

// The oracle of the NBS tests: every pair (a < b) whose boxes, grown by the buffer, overlap.
std::vector<std::pair<uint32_t, uint32_t>> brute_pairs(const std::vector<double>& x0, const std::vector<double>& x1,
                                                       const std::vector<double>& y0, const std::vector<double>& y1,
                                                       double buffer) {
  std::vector<std::pair<uint32_t, uint32_t>> out;
  const uint32_t n = static_cast<uint32_t>(x0.size());
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t b = a + 1; b < n; ++b)
      if (x0[a] - buffer < x1[b] && x0[b] - buffer < x1[a] && y0[a] - buffer < y1[b] && y0[b] - buffer < y1[a])
        out.emplace_back(a, b);
  return out;
}

}  // namespace

// NBS returns exactly the pairs of a brute-force search (boxes closer than the buffer) on
// 10 random sets of 1k to 10k boxes of mixed sizes (1 to 10 length units).
TEST(Nbs, EqualsBruteForce) {
  std::mt19937_64 rng(12345);
  for (int set = 0; set < 10; ++set) {
    const std::size_t n = 1000 + set * 1000;
    std::uniform_real_distribution<double> pos(0.0, std::sqrt(static_cast<double>(n)) * 6.0), size(1.0, 10.0);
    std::vector<double> x0(n), x1(n), y0(n), y1(n);
    for (std::size_t i = 0; i < n; ++i) {
      x0[i] = pos(rng);
      y0[i] = pos(rng) * 0.5;
      x1[i] = x0[i] + size(rng);
      y1[i] = y0[i] + size(rng);
    }
    const double buffer = 0.5 + 0.2 * set;
    const auto nbs = nbs_candidates(x0, x1, y0, y1, buffer);
    const auto brute = brute_pairs(x0, x1, y0, y1, buffer);
    EXPECT_EQ(nbs, brute) << "set " << set << ": " << nbs.size() << " vs " << brute.size() << " pairs";
    EXPECT_GT(brute.size(), n / 2) << "the sets must be dense enough to test anything";
  }
}

// The same on graded sets, where the search splits the boxes into size classes: a fine zone
// of boxes 0.05-0.1 in the middle, coarser ones of 0.5-1 and 4-8 around and over it (every
// class meets the others), a few slivers of zero height and one box spanning the set; the
// pairs must be exactly the brute-force ones, for buffers of 0 and 0.02.
TEST(Nbs, EqualsBruteForceOnGradedSets) {
  std::mt19937_64 rng(321);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int set = 0; set < 4; ++set) {
    std::vector<double> x0, x1, y0, y1;
    auto add = [&](double xa, double ya, double w, double h) {
      x0.push_back(xa);
      y0.push_back(ya);
      x1.push_back(xa + w);
      y1.push_back(ya + h);
    };
    for (int i = 0; i < 3000; ++i) add(4.0 + 2.0 * u(rng), 4.0 + 2.0 * u(rng), 0.05 + 0.05 * u(rng), 0.05 + 0.05 * u(rng));
    for (int i = 0; i < 400; ++i) add(10.0 * u(rng), 10.0 * u(rng), 0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng));
    for (int i = 0; i < 20; ++i) add(10.0 * u(rng), 10.0 * u(rng), 4.0 + 4.0 * u(rng), 4.0 + 4.0 * u(rng));
    for (int i = 0; i < 10; ++i) add(4.0 + 2.0 * u(rng), 4.0 + 2.0 * u(rng), 0.3 * u(rng), 0.0);
    add(-1.0, 5.0, 12.0, 0.01);
    const double buffer = set % 2 ? 0.02 : 0.0;
    const uint32_t n = static_cast<uint32_t>(x0.size());
    const auto nbs = nbs_candidates(x0, x1, y0, y1, buffer);
    const auto brute = brute_pairs(x0, x1, y0, y1, buffer);
    EXPECT_EQ(nbs, brute) << "set " << set << ": " << nbs.size() << " vs " << brute.size() << " pairs";
    EXPECT_GT(brute.size(), n) << "the sets must be dense enough to test anything";
  }
}

// The broadphase searches again exactly when some node has moved more than half the buffer
// since the last search. Each node in turn is moved by 0.49 and then 0.51 of the buffer
// (along x or y), all others where the last search left them: the first must not search,
// the second must (the oracle: the rule itself, node by node, against the check's reduction).
namespace {
// Two discs 0.2 mm apart, in contact by the scene's pairs.
World two_discs() {
  return world_from(contact_header(1e-5) + disc_body("left", -0.0101, 0.0, 0.01, 0.0, 0.0, 0.001) +
                    disc_body("right", 0.0101, 0.0, 0.01, 0.0, 0.0, 0.001) + "[contact]\npairs = \"all\"\n");
}
}  // namespace

TEST(Nbs, TravelCheckSearchesWhenANodeHasMovedHalfTheBuffer) {
  World w = two_discs();
  auto& S = w.state.contact;
  const StepInfo info;
  nbs_broadphase(w.model, w.state, info);  // the first search
  const double b = w.model.contact.buffer;
  ASSERT_GT(b, 0.0);
  const std::size_t n = w.model.nodes.size();
  for (std::size_t k = 0; k < n; ++k) {
    double& c = k % 2 ? w.state.nodes.y[k] : w.state.nodes.x[k];
    const double c0 = c;
    c = c0 + 0.49 * b;
    const uint64_t before = S.searches;
    nbs_broadphase(w.model, w.state, info);
    ASSERT_EQ(S.searches, before) << "node " << k << " moved 0.49 of the buffer";
    c = c0 + 0.51 * b;
    nbs_broadphase(w.model, w.state, info);
    ASSERT_EQ(S.searches, before + 1) << "node " << k << " moved 0.51 of the buffer";
    c = c0;
    S.ref_x[k] = w.state.nodes.x[k];
    S.ref_y[k] = w.state.nodes.y[k];
  }
  std::printf("travel check: %zu nodes, each found\n", n);
}

// A node whose triangles have all died cannot bring a pair into contact, so its travel asks
// for no search (ContactState::watch): the beam's late phase had a node of torn elements
// flying off at 915 m/s, which searched every 38 steps. A node of one alive triangle among
// dead ones still counts, and a death itself asks for a search that renews the watch.
TEST(Nbs, NodesLeftByDeadTrianglesAloneDoNotTriggerASearch) {
  World w = two_discs();
  auto& S = w.state.contact;
  const StepInfo info;
  nbs_broadphase(w.model, w.state, info);
  const auto& T = w.model.triangles;
  // Kill every triangle around node v = the first corner of triangle 0.
  const uint32_t v = T.n0[0];
  uint32_t killed = 0;
  for (uint32_t t = 0; t < T.size(); ++t)
    if (T.n0[t] == v || T.n1[t] == v || T.n2[t] == v) w.state.triangles.alive[t] = 0, ++killed;
  ASSERT_GT(killed, 0u);
  S.refresh = true;  // as fracture_update asks at a death
  nbs_broadphase(w.model, w.state, info);
  const uint64_t after_death = S.searches;
  w.state.nodes.x[v] += 1.0;  // a metre: far past the buffer
  nbs_broadphase(w.model, w.state, info);
  EXPECT_EQ(S.searches, after_death) << "a node of dead triangles alone triggered a search";
  // A node that still has an alive triangle: the same move searches.
  uint32_t u = v;
  for (uint32_t t = 0; t < T.size(); ++t)
    if (w.state.triangles.alive[t]) {
      u = T.n0[t];
      break;
    }
  w.state.nodes.x[u] += 0.51 * w.model.contact.buffer;
  nbs_broadphase(w.model, w.state, info);
  EXPECT_EQ(S.searches, after_death + 1) << "a node of an alive triangle moved past half the buffer without a search";
}
