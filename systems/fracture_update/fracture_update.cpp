#include "systems/fracture_update/fracture_update.h"

#include <cstdint>
#include <cstring>
#include <numeric>

namespace shatter {

namespace {
// Eight 0/1 flags from i on, as one word: the scans below skip eight entities at a time where
// a byte-wise combination of two flag columns is zero (most entities, most steps).
inline uint64_t flags8(const std::vector<uint8_t>& v, uint32_t i) {
  uint64_t w;
  std::memcpy(&w, v.data() + i, 8);
  return w;
}

// body(i) for every i in [0, n) but those of the blocks of eight (from a multiple of eight)
// whose word(i), the eight entities' flags combined, is zero; body checks its entity itself.
template <class Word, class Body>
inline void scan_flags(uint32_t n, Word word, Body body) {
  for (uint32_t i = 0; i < n; ++i) {
    if ((i & 7) == 0 && i + 8 <= n && word(i) == 0) {
      i += 7;  // none of the eight
      continue;
    }
    body(i);
  }
}

// A flawless interior: the joints that damage first reached this step (onset) reach their
// neighbours (the other crack joints of their two triangles), which may take damage from the
// next step on. In joint order, so the same on any thread count.
void reach_neighbours(const Model& model, State& state) {
  auto& JS = state.joints;
  if (JS.onset.empty()) return;
  const auto& nb = model.joints.neighbours;
  scan_flags(static_cast<uint32_t>(JS.onset.size()), [&](uint32_t j) { return flags8(JS.onset, j); }, [&](uint32_t j) {
    if (!JS.onset[j]) return;
    JS.onset[j] = 0;
    for (int k = 0; k < 4; ++k)
      if (nb[4 * j + k] != kNoJoint) JS.unreached[nb[4 * j + k]] = 0;
  });
}
}  // namespace

void fracture_update(const Model& model, State& state, const StepInfo& step) {
  reach_neighbours(model, state);
  if (model.any_tearing) {
    const auto& T = model.triangles;
    auto& TS = state.triangles;
    auto& E = state.events;
    const auto tearing_alive = [&](uint32_t t) { return flags8(TS.tearing, t) & flags8(TS.alive, t); };
    scan_flags(static_cast<uint32_t>(T.size()), tearing_alive, [&](uint32_t t) {
      if (!TS.tearing[t] || !TS.alive[t]) return;
      TS.alive[t] = 0;
      E.tear_time.push_back(step.t);
      E.tear_x.push_back((state.nodes.x[T.n0[t]] + state.nodes.x[T.n1[t]] + state.nodes.x[T.n2[t]]) / 3.0);
      E.tear_y.push_back((state.nodes.y[T.n0[t]] + state.nodes.y[T.n1[t]] + state.nodes.y[T.n2[t]]) / 3.0);
      E.tear_triangle.push_back(t);
      E.tear_body.push_back(T.body[t]);
      ++E.dead;
      state.contact.refresh = true;
    });
  }
  const auto& J = model.joints;
  auto& JS = state.joints;
  auto& E = state.events;
  const auto& x = state.nodes.x;
  const auto& y = state.nodes.y;
  const auto failing_unbroken = [&](uint32_t j) { return flags8(JS.failing, j) & ~flags8(JS.broken, j); };
  scan_flags(static_cast<uint32_t>(J.size()), failing_unbroken, [&](uint32_t j) {
    if (!JS.failing[j] || JS.broken[j]) return;
    JS.broken[j] = 1;
    const bool interface = j >= model.xn_begin && j < model.xn_end;
    if (interface) {  // mode ratio at break (seed Eq 31): W_I / W_II, > 1 is Mode I dominant
      const uint32_t k = j - model.xn_begin;
      state.iface.mode_ratio[k] = state.iface.work_normal[k] / state.iface.work_shear[k];
    }
    const uint32_t body = model.triangles.body[J.tri_a[j]];
    E.time.push_back(step.t);
    E.x.push_back(0.25 * (x[J.i0[j]] + x[J.i1[j]] + x[J.j0[j]] + x[J.j1[j]]));
    E.y.push_back(0.25 * (y[J.i0[j]] + y[J.i1[j]] + y[J.j0[j]] + y[J.j1[j]]));
    E.joint.push_back(j);
    E.body.push_back(body);
    if (!interface && !(E.first_break[body] <= step.t)) E.first_break[body] = step.t;  // NaN compares false
    ++E.tri_broken[J.tri_a[j]];
    ++E.tri_broken[J.tri_b[j]];
    state.contact.refresh = true;  // the pairs next to it become active
    ++E.broken;
  });
}

namespace {
uint32_t find(std::vector<uint32_t>& p, uint32_t a) {
  while (p[a] != a) {
    p[a] = p[p[a]];
    a = p[a];
  }
  return a;
}
void unite(std::vector<uint32_t>& p, uint32_t a, uint32_t b) {
  a = find(p, a);
  b = find(p, b);
  if (a == b) return;
  if (a < b) p[b] = a;
  else p[a] = b;
}
}  // namespace

std::vector<uint32_t> fragments(const Model& model, const State& state) {
  const auto& T = model.triangles;
  const std::size_t nt = T.size();
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  // Triangles that share a node belong together (uncracked bodies share nodes).
  std::vector<uint32_t> first(model.nodes.size(), UINT32_MAX);
  for (uint32_t t = 0; t < nt; ++t)
    for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]}) {
      if (first[n] == UINT32_MAX) first[n] = t;
      else unite(parent, first[n], t);
    }
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    if (!state.joints.broken[j]) unite(parent, model.joints.tri_a[j], model.joints.tri_b[j]);
  std::vector<uint32_t> out(nt);
  for (uint32_t t = 0; t < nt; ++t) out[t] = find(parent, t);
  return out;
}

}  // namespace shatter
