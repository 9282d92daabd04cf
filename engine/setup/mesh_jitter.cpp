#include "engine/setup/mesh_jitter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "engine/setup/draw.h"

namespace shatter {

double triangle_quality(double x0, double y0, double x1, double y1, double x2, double y2) {
  const double a2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);  // twice the signed area
  const double s = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (x2 - x1) * (x2 - x1) + (y2 - y1) * (y2 - y1) +
                   (x0 - x2) * (x0 - x2) + (y0 - y2) * (y0 - y2);
  return 2.0 * std::sqrt(3.0) * a2 / s;
}

namespace {

double quality_of(const RawMesh& m, uint32_t t) {
  const uint32_t* n = &m.tri[3 * t];
  return triangle_quality(m.x[n[0]], m.y[n[0]], m.x[n[1]], m.y[n[1]], m.x[n[2]], m.y[n[2]]);
}

}  // namespace

std::vector<std::pair<uint32_t, uint32_t>> boundary_edges(const RawMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, std::pair<int, std::pair<uint32_t, uint32_t>>> count;
  for (std::size_t t = 0; t < m.triangles(); ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = m.tri[3 * t + e], b = m.tri[3 * t + (e + 1) % 3];
      auto& c = count[{std::min(a, b), std::max(a, b)}];
      ++c.first;
      c.second = {a, b};
    }
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (const auto& [edge, c] : count)
    if (c.first == 1) out.push_back(c.second);
  return out;
}

std::vector<uint8_t> boundary_nodes(const RawMesh& m) {
  std::vector<uint8_t> on(m.x.size(), 0);
  for (const auto& [a, b] : boundary_edges(m)) on[a] = on[b] = 1;
  return on;
}

JitterReport jitter_mesh(RawMesh& m, uint64_t seed, uint64_t body) {
  JitterReport r;
  const std::size_t nn = m.x.size(), nt = m.triangles();
  std::vector<std::vector<uint32_t>> around(nn);
  for (uint32_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) around[m.tri[3 * t + c]].push_back(t);
  double sign = 1;  // the mesh's orientation (Gmsh's may be clockwise)
  for (uint32_t t = 0; t < nt; ++t) {
    const double q = quality_of(m, t);
    sign = q < 0 ? -1 : 1;
    r.min_quality_before = std::min(r.min_quality_before, std::abs(q));
  }
  const std::vector<uint8_t> boundary = boundary_nodes(m);
  const uint64_t stream = 0x6a697474ULL ^ (body << 32);  // "jitt" and the body
  for (uint32_t n = 0; n < nn; ++n) {
    if (boundary[n] || around[n].empty()) continue;
    double h = INFINITY, floor_q = 0.5;
    for (uint32_t t : around[n]) {
      floor_q = std::min(floor_q, sign * quality_of(m, t));
      for (int c = 0; c < 3; ++c) {
        const uint32_t k = m.tri[3 * t + c];
        if (k != n) h = std::min(h, std::hypot(m.x[k] - m.x[n], m.y[k] - m.y[n]));
      }
    }
    const double phi = 2.0 * M_PI * uniform_draw(seed, stream, 2 * uint64_t(n));
    const double rad = 0.3 * h * std::sqrt(uniform_draw(seed, stream, 2 * uint64_t(n) + 1));
    const double x = m.x[n], y = m.y[n];
    m.x[n] = x + rad * std::cos(phi);
    m.y[n] = y + rad * std::sin(phi);
    bool ok = true;
    for (uint32_t t : around[n]) ok = ok && sign * quality_of(m, t) >= floor_q;
    if (ok) {
      ++r.moved;
      continue;
    }
    m.x[n] = x;
    m.y[n] = y;
    ++r.kept;
  }
  r.min_quality_after = 1;
  for (uint32_t t = 0; t < nt; ++t) r.min_quality_after = std::min(r.min_quality_after, sign * quality_of(m, t));
  return r;
}

}  // namespace shatter
