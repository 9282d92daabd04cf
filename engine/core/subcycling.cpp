#include "engine/core/subcycling.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/timestep.h"

namespace shatter {

namespace {

// The triangle's own level: the largest k <= levels with limit >= 2^k dt_stable.
uint8_t own_level(double limit, double dt_stable, int levels) {
  int k = 0;
  while (k < levels && limit >= std::ldexp(dt_stable, k + 1)) ++k;
  return static_cast<uint8_t>(k);
}

// Each block takes its lowest level: the blocks are the aligned runs of kLevelBlock entries,
// split where the entity's body changes (so that one body's level never lowers another's).
template <class BodyOf>
void block_min(std::vector<uint8_t>& level, const BodyOf& body) {
  for (std::size_t b = 0; b < level.size();) {
    std::size_t e = b + 1;
    while (e < level.size() && e % kLevelBlock != 0 && body(e) == body(b)) ++e;
    const auto first = level.begin() + static_cast<std::ptrdiff_t>(b), last = level.begin() + static_cast<std::ptrdiff_t>(e);
    std::fill(first, last, *std::min_element(first, last));
    b = e;
  }
}

// Each node's own level: the lowest of its triangles' (0 where constrained or in none).
std::vector<uint8_t> node_levels(const Model& m) {
  const auto& T = m.triangles;
  const auto& N = m.nodes;
  std::vector<uint8_t> level(N.size(), static_cast<uint8_t>(m.subcycling)), in_triangle(N.size(), 0);
  const std::vector<double> rows = stiffness_row_sums(m);
  for (uint32_t t = 0; t < T.size(); ++t) {
    const uint8_t k = own_level(stepping_limit(m, rows, t), m.dt_stable, m.subcycling);
    for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]}) {
      level[n] = std::min(level[n], k);
      in_triangle[n] = 1;
    }
  }
  for (std::size_t n = 0; n < N.size(); ++n)
    if (N.constrained[n] || !in_triangle[n]) level[n] = 0;
  return level;
}

}  // namespace

void assign_levels(Model& m) {
  auto& N = m.nodes;
  auto& T = m.triangles;
  auto& J = m.joints;
  N.level.clear();
  T.level.clear();
  J.level.clear();
  if (m.subcycling <= 0) return;
  N.level = node_levels(m);
  T.level.resize(T.size());
  J.level.resize(J.size());
  // Lowering a level is always safe (more updates); the rules are kept by lowering until they
  // hold: a triangle's and a joint's level at most its nodes', equal over the aligned blocks of
  // triangles and of joints, and a viscous_midpoint triangle's nodes at its level (it integrates
  // them; the triangle's own nodes, so this lowers no other triangle's).
  for (bool fell = true; fell;) {
    for (uint32_t t = 0; t < T.size(); ++t)
      T.level[t] = std::min({N.level[T.n0[t]], N.level[T.n1[t]], N.level[T.n2[t]]});
    block_min(T.level, [&](std::size_t t) { return T.body[t]; });
    for (uint32_t j = 0; j < J.size(); ++j)
      J.level[j] = std::min({N.level[J.i0[j]], N.level[J.i1[j]], N.level[J.j0[j]], N.level[J.j1[j]]});
    block_min(J.level, [&](std::size_t j) { return T.body[J.tri_a[j]]; });
    fell = false;
    for (uint32_t t = m.elastic_begin; t < m.elastic_end; ++t) {
      if (!m.materials.viscous_midpoint[T.material[t]]) continue;
      for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]})
        if (N.level[n] > T.level[t]) {
          N.level[n] = T.level[t];
          fell = true;
        }
    }
  }
}

std::string subcycling_summary(const Model& m) {
  if (m.nodes.level.empty()) return {};
  const int top = m.subcycling;
  std::vector<uint64_t> tri(top + 1, 0), joint(top + 1, 0);
  for (uint8_t k : m.triangles.level) ++tri[k];
  for (uint8_t k : m.joints.level) ++joint[k];
  double work = 0;
  std::string levels;
  for (int k = 0; k <= top; ++k) {
    work += std::ldexp(static_cast<double>(tri[k] + joint[k]), -k);
    levels += fmt::format("{}{} dt: {} triangles, {} joints", k ? "; " : "", 1 << k, tri[k], joint[k]);
  }
  const double all = static_cast<double>(m.triangles.size() + m.joints.size());
  return fmt::format("subcycling (time.subcycling = {}): {}; triangle and joint evaluations per step {:.3f} of a step "
                     "without it ({:.2f}x fewer); contact pairs every step",
                     top, levels, all > 0 ? work / all : 1.0, work > 0 ? all / work : 1.0);
}

}  // namespace shatter
