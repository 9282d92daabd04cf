#include "engine/setup/mesh_delaunay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/setup/draw.h"
#include "engine/setup/mesh_jitter.h"

namespace shatter {

namespace {

double orient(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

// > 0 where d lies inside the circle through the counter-clockwise a, b, c.
double in_circle(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
  const double adx = ax - dx, ady = ay - dy, bdx = bx - dx, bdy = by - dy, cdx = cx - dx, cdy = cy - dy;
  const double a2 = adx * adx + ady * ady, b2 = bdx * bdx + bdy * bdy, c2 = cdx * cdx + cdy * cdy;
  return adx * (bdy * c2 - b2 * cdy) - ady * (bdx * c2 - b2 * cdx) + a2 * (bdx * cdy - bdy * cdx);
}

// Bowyer-Watson on a super triangle: nb[k] is the triangle across the edge opposite v[k].
class Triangulation {
 public:
  Triangulation(std::vector<double> x, std::vector<double> y) : X(std::move(x)), Y(std::move(y)) {
    const auto [x0, x1] = std::minmax_element(X.begin(), X.end());
    const auto [y0, y1] = std::minmax_element(Y.begin(), Y.end());
    const double cx = 0.5 * (*x0 + *x1), cy = 0.5 * (*y0 + *y1), L = std::max(*x1 - *x0, *y1 - *y0) + 1e-300;
    super_ = static_cast<uint32_t>(X.size());
    X.insert(X.end(), {cx - 20 * L, cx + 20 * L, cx});
    Y.insert(Y.end(), {cy - 10 * L, cy - 10 * L, cy + 20 * L});
    T.push_back({{super_, super_ + 1, super_ + 2}, {-1, -1, -1}});
    mark.push_back(0);
  }

  void insert(uint32_t p) {
    ++stamp_;
    const int32_t t0 = locate(p);
    cavity_.assign(1, t0);
    stack_.assign(1, t0);
    rim_.clear();
    mark[t0] = stamp_;
    while (!stack_.empty()) {
      const int32_t t = stack_.back();
      stack_.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int32_t n = T[t].nb[k];
        if (n >= 0 && mark[n] != stamp_) {
          const auto& v = T[n].v;
          if (in_circle(X[v[0]], Y[v[0]], X[v[1]], Y[v[1]], X[v[2]], Y[v[2]], X[p], Y[p]) > 0) {
            mark[n] = stamp_;
            cavity_.push_back(n);
            stack_.push_back(n);
            continue;
          }
        }
        if (n < 0 || mark[n] != stamp_) rim_.push_back({T[t].v[(k + 1) % 3], T[t].v[(k + 2) % 3], n});
      }
    }
    fill(p);
  }

  // The triangles without a super vertex.
  std::vector<uint32_t> triangles() const {
    std::vector<uint32_t> out;
    for (std::size_t t = 0; t < T.size(); ++t) {
      if (!alive_at(t)) continue;
      const auto& v = T[t].v;
      if (v[0] >= super_ || v[1] >= super_ || v[2] >= super_) continue;
      out.insert(out.end(), {v[0], v[1], v[2]});
    }
    return out;
  }

 private:
  struct Tri {
    std::array<uint32_t, 3> v;
    std::array<int32_t, 3> nb;
  };
  struct Edge {
    uint32_t a, b;
    int32_t outer;  // the triangle beyond the rim, -1 for none
  };
  std::vector<int32_t> cavity_, stack_, made_;  // one insertion's work, kept to save allocations
  std::vector<Edge> rim_;
  std::vector<double> X, Y;
  std::vector<Tri> T;
  std::vector<uint64_t> mark;     // the insertion that last visited a triangle
  std::vector<uint8_t> dead_;     // removed triangles (their slots reused)
  std::vector<int32_t> free_;
  uint64_t stamp_ = 0;
  uint32_t super_ = 0;
  int32_t last_ = 0;

  bool alive_at(std::size_t t) const { return t >= dead_.size() || !dead_[t]; }

  // The triangle holding p: a walk from the last one made, a scan if the walk does not end.
  int32_t locate(uint32_t p) {
    int32_t t = last_;
    for (std::size_t step = 0; step < T.size() + 3; ++step) {
      int k = 0;
      for (; k < 3; ++k) {
        const auto& v = T[t].v;
        const uint32_t a = v[(k + 1) % 3], b = v[(k + 2) % 3];
        if (orient(X[a], Y[a], X[b], Y[b], X[p], Y[p]) < 0 && T[t].nb[k] >= 0) break;
      }
      if (k == 3) return t;
      t = T[t].nb[k];
    }
    for (std::size_t s = 0; s < T.size(); ++s) {
      if (!alive_at(s)) continue;
      const auto& v = T[s].v;
      bool in = true;
      for (int k = 0; k < 3; ++k)
        in = in && orient(X[v[(k + 1) % 3]], Y[v[(k + 1) % 3]], X[v[(k + 2) % 3]], Y[v[(k + 2) % 3]], X[p], Y[p]) >= 0;
      if (in) return static_cast<int32_t>(s);
    }
    throw std::runtime_error("delaunay: a point outside every triangle");
  }

  // The cavity's triangles removed, a fan of new ones from p to its rim.
  void fill(uint32_t p) {
    if (dead_.size() < T.size()) dead_.resize(T.size(), 0);
    for (int32_t t : cavity_) {
      dead_[t] = 1;
      free_.push_back(t);
    }
    made_.assign(rim_.size(), -1);
    for (std::size_t i = 0; i < rim_.size(); ++i) {
      int32_t t;
      if (!free_.empty()) {
        t = free_.back();
        free_.pop_back();
        dead_[t] = 0;
      } else {
        t = static_cast<int32_t>(T.size());
        T.push_back({});
        mark.push_back(0);
        dead_.push_back(0);
      }
      T[t] = {{rim_[i].a, rim_[i].b, p}, {-1, -1, rim_[i].outer}};
      made_[i] = t;
      if (rim_[i].outer >= 0)
        for (int k = 0; k < 3; ++k) {
          const auto& v = T[rim_[i].outer].v;
          if (v[(k + 1) % 3] == rim_[i].b && v[(k + 2) % 3] == rim_[i].a) T[rim_[i].outer].nb[k] = t;
        }
    }
    // Across (b, p) lies the new triangle starting at b; across (p, a) the one ending at a.
    for (std::size_t i = 0; i < rim_.size(); ++i)
      for (std::size_t j = 0; j < rim_.size(); ++j) {
        if (rim_[j].a == rim_[i].b) T[made_[i]].nb[0] = made_[j];
        if (rim_[j].b == rim_[i].a) T[made_[i]].nb[1] = made_[j];
      }
    last_ = made_.front();
  }
};

// Points in a fixed, spatially coherent order: columns of width w, up and down in turn.
std::vector<uint32_t> insertion_order(const std::vector<double>& x, const std::vector<double>& y, double w) {
  std::vector<uint32_t> order(x.size());
  std::iota(order.begin(), order.end(), 0u);
  const double x0 = *std::min_element(x.begin(), x.end());
  auto col = [&](uint32_t i) { return static_cast<int64_t>(std::floor((x[i] - x0) / w)); };
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const int64_t ca = col(a), cb = col(b);
    if (ca != cb) return ca < cb;
    return (ca % 2 == 0) ? y[a] < y[b] : y[a] > y[b];
  });
  return order;
}

}  // namespace

std::vector<uint32_t> delaunay(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 3) return {};
  const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
  const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
  const double area = std::max((*x1 - *x0) * (*y1 - *y0), 1e-300);
  Triangulation tr(x, y);
  for (uint32_t i : insertion_order(x, y, 8.0 * std::sqrt(area / static_cast<double>(x.size())))) tr.insert(i);
  return tr.triangles();
}

namespace {

// Points (or triangles, by their boxes) in square cells of side c.
struct Grid {
  double c;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells;
  int64_t cell(double x) const { return static_cast<int64_t>(std::floor(x / c)); }
  static int64_t key(int64_t i, int64_t j) { return (i << 32) ^ (j & 0xffffffffLL); }
  void add(uint32_t id, double x, double y) { cells[key(cell(x), cell(y))].push_back(id); }
  void remove(uint32_t id, double x, double y) {
    auto& v = cells[key(cell(x), cell(y))];
    v.erase(std::find(v.begin(), v.end(), id));
  }
  template <class F>
  void near(double x, double y, double r, F&& f) const {
    for (int64_t i = cell(x - r); i <= cell(x + r); ++i)
      for (int64_t j = cell(y - r); j <= cell(y + r); ++j) {
        const auto it = cells.find(key(i, j));
        if (it != cells.end())
          for (uint32_t id : it->second) f(id);
      }
  }
};

// The body as its original triangles: whether a point lies in one of them.
struct Domain {
  const std::vector<double>& x;
  const std::vector<double>& y;
  const std::vector<uint32_t>& tri;
  Grid grid;
  Domain(const std::vector<double>& x_, const std::vector<double>& y_, const std::vector<uint32_t>& t, double c)
      : x(x_), y(y_), tri(t), grid{c, {}} {
    for (uint32_t k = 0; 3 * k < tri.size(); ++k) {
      double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
      for (int v = 0; v < 3; ++v) {
        lo[0] = std::min(lo[0], x[tri[3 * k + v]]), hi[0] = std::max(hi[0], x[tri[3 * k + v]]);
        lo[1] = std::min(lo[1], y[tri[3 * k + v]]), hi[1] = std::max(hi[1], y[tri[3 * k + v]]);
      }
      for (int64_t i = grid.cell(lo[0]); i <= grid.cell(hi[0]); ++i)
        for (int64_t j = grid.cell(lo[1]); j <= grid.cell(hi[1]); ++j) grid.cells[Grid::key(i, j)].push_back(k);
    }
  }
  bool contains(double px, double py) const {
    bool in = false;
    grid.near(px, py, 0.0, [&](uint32_t k) {
      const uint32_t* n = &tri[3 * k];
      bool left = true, right = true;  // either orientation of the body's triangles
      for (int e = 0; e < 3; ++e) {
        const double o = orient(x[n[e]], y[n[e]], x[n[(e + 1) % 3]], y[n[(e + 1) % 3]], px, py);
        left = left && o >= 0;
        right = right && o <= 0;
      }
      in = in || left || right;
    });
    return in;
  }
};

// The smallest positive value (the smallest spacing of nodes that have triangles).
double smallest_positive(const std::vector<double>& s) {
  return *std::min_element(s.begin(), s.end(), [](double a, double b) { return a > 0 && (b <= 0 || a < b); });
}

// The edges as (smaller node, larger node), sorted.
std::vector<std::pair<uint32_t, uint32_t>> undirected(std::vector<std::pair<uint32_t, uint32_t>> e) {
  for (auto& [a, b] : e)
    if (a > b) std::swap(a, b);
  std::sort(e.begin(), e.end());
  return e;
}

// Each node's mean edge length in the mesh.
std::vector<double> spacing(const RawMesh& m) {
  std::vector<double> sum(m.x.size(), 0.0), count(m.x.size(), 0.0);
  for (std::size_t t = 0; t < m.triangles(); ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = m.tri[3 * t + e], b = m.tri[3 * t + (e + 1) % 3];
      const double l = std::hypot(m.x[b] - m.x[a], m.y[b] - m.y[a]);
      sum[a] += l, sum[b] += l, count[a] += 1, count[b] += 1;
    }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = count[i] > 0 ? sum[i] / count[i] : 0.0;
  return sum;
}

double area_of(const std::vector<double>& x, const std::vector<double>& y, const std::vector<uint32_t>& tri) {
  double a = 0;  // unsigned: the body's triangles may turn either way
  for (std::size_t k = 0; k < tri.size(); k += 3)
    a += 0.5 * std::abs(orient(x[tri[k]], y[tri[k]], x[tri[k + 1]], y[tri[k + 1]], x[tri[k + 2]], y[tri[k + 2]]));
  return a;
}

// The moves (the header's rules): candidates drawn per node and per try, kept if they pass.
class Mover {
 public:
  // cell: the grids' cell size, the smallest spacing.
  Mover(RawMesh& m, const std::vector<double>& s, const std::vector<std::pair<uint32_t, uint32_t>>& bedges,
        const Domain& domain, uint64_t seed, uint64_t body, double cell)
      : m_(m), s_(s), bedges_(bedges), domain_(domain), seed_(seed), stream_(0x64656c61ULL ^ (body << 32)),
        nodes_{cell, {}}, edges_{cell, {}} {
    for (uint32_t i = 0; i < m.x.size(); ++i) nodes_.add(i, m.x[i], m.y[i]);
    for (uint32_t e = 0; e < bedges.size(); ++e) {
      const auto [a, b] = bedges[e];
      edges_.add(e, 0.5 * (m.x[a] + m.x[b]), 0.5 * (m.y[a] + m.y[b]));
      reach_ = std::max(reach_, 0.5 * std::hypot(m.x[b] - m.x[a], m.y[b] - m.y[a]));
    }
  }

  // Try `attempt` (0, 1, ...) of node n: uniform in a disc of radius s/2 halved per attempt;
  // the node moves there if the point passes the checks. Returns whether it moved.
  bool attempt(uint32_t n, uint32_t attempt) {
    const uint64_t i = 2 * (uint64_t(attempt) * m_.x.size() + n);
    const double phi = 2.0 * M_PI * uniform_draw(seed_, stream_, i);
    const double rad = 0.5 * s_[n] * std::ldexp(1.0, -static_cast<int>(attempt)) * std::sqrt(uniform_draw(seed_, stream_, i + 1));
    const double px = m_.x[n] + rad * std::cos(phi), py = m_.y[n] + rad * std::sin(phi);
    if (!fits(n, px, py)) return false;
    place(n, px, py);
    return true;
  }

  void place(uint32_t n, double px, double py) {
    nodes_.remove(n, m_.x[n], m_.y[n]);
    m_.x[n] = px;
    m_.y[n] = py;
    nodes_.add(n, px, py);
  }

 private:
  bool fits(uint32_t n, double px, double py) const {
    bool ok = domain_.contains(px, py);
    if (ok)
      nodes_.near(px, py, 0.5 * s_[n], [&](uint32_t k) {
        if (k != n && std::hypot(m_.x[k] - px, m_.y[k] - py) < 0.5 * std::min(s_[n], s_[k] > 0 ? s_[k] : s_[n])) ok = false;
      });
    if (ok)
      edges_.near(px, py, 1.05 * reach_, [&](uint32_t e) {
        const auto [a, b] = bedges_[e];
        const double mx = 0.5 * (m_.x[a] + m_.x[b]), my = 0.5 * (m_.y[a] + m_.y[b]);
        const double r = 0.5 * std::hypot(m_.x[b] - m_.x[a], m_.y[b] - m_.y[a]);
        if (std::hypot(px - mx, py - my) < 1.05 * r) ok = false;
      });
    return ok;
  }

  RawMesh& m_;
  const std::vector<double>& s_;
  const std::vector<std::pair<uint32_t, uint32_t>>& bedges_;
  const Domain& domain_;
  uint64_t seed_, stream_;
  Grid nodes_, edges_;
  double reach_ = 0;  // the largest boundary half-edge
};

// The triangulation's triangles whose centroids lie in the body; refused if a boundary edge,
// a node or the area was lost.
std::vector<uint32_t> inside_triangles(const RawMesh& m, const Domain& domain, double area,
                                       const std::vector<std::pair<uint32_t, uint32_t>>& bedges) {
  std::vector<uint32_t> all = delaunay(m.x, m.y), out;
  for (std::size_t k = 0; k < all.size(); k += 3) {
    const double cx = (m.x[all[k]] + m.x[all[k + 1]] + m.x[all[k + 2]]) / 3.0;
    const double cy = (m.y[all[k]] + m.y[all[k + 1]] + m.y[all[k + 2]]) / 3.0;
    if (domain.contains(cx, cy)) out.insert(out.end(), {all[k], all[k + 1], all[k + 2]});
  }
  const bool outline = undirected(boundary_edges(RawMesh{m.x, m.y, out})) == undirected(bedges);
  std::vector<uint8_t> used(m.x.size(), 0);
  for (uint32_t v : out) used[v] = 1;
  const bool nodes = std::find(used.begin(), used.end(), 0) == used.end();
  const bool kept_area = std::abs(area_of(m.x, m.y, out) - area) <= 1e-9 * area;
  if (!outline || !nodes || !kept_area)
    throw std::runtime_error(std::string("mesh_jitter = \"delaunay\": the new triangulation lost ") +
                             (!outline ? "the outline" : !kept_area ? "area" : "a node"));
  return out;
}

// A triangle's smallest altitude: twice its area over its longest edge.
double smallest_altitude(const RawMesh& m, const uint32_t* v) {
  double longest = 0;
  for (int e = 0; e < 3; ++e)
    longest = std::max(longest, std::hypot(m.x[v[(e + 1) % 3]] - m.x[v[e]], m.y[v[(e + 1) % 3]] - m.y[v[e]]));
  const double twice_area = std::abs(orient(m.x[v[0]], m.y[v[0]], m.x[v[1]], m.y[v[1]], m.x[v[2]], m.y[v[2]]));
  return longest > 0 ? twice_area / longest : 0.0;
}

// The node of triangle v that moved farthest from (x0, y0), or none (-1) if none moved.
int64_t farthest_moved(const RawMesh& m, const uint32_t* v, const std::vector<double>& x0, const std::vector<double>& y0) {
  int64_t far = -1;
  double d_far = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::hypot(m.x[v[k]] - x0[v[k]], m.y[v[k]] - y0[v[k]]);
    if (d > d_far) d_far = d, far = v[k];
  }
  return far;
}

double quality_of(const RawMesh& m, const uint32_t* v) {
  return triangle_quality(m.x[v[0]], m.y[v[0]], m.x[v[1]], m.y[v[1]], m.x[v[2]], m.y[v[2]]);
}

// What every new triangle must keep (the header's floor): its smallest altitude and quality.
struct Floor {
  double altitude = 0, quality = 0;
  bool passes(const RawMesh& m, const uint32_t* v) const {
    return smallest_altitude(m, v) >= altitude && quality_of(m, v) >= quality;
  }
};

constexpr uint8_t kRetries = 3;  // shorter draws tried before a node goes back (halving the radius each)

// The floor (the header): triangulates, and while some triangle falls below it, tries its
// farthest-moved node again from where Gmsh had it at half the radius (kRetries times), else
// puts it back, and triangulates again. Each pass retires at least one try, so it ends.
// Returns how many nodes were put back.
std::size_t keep_floor(RawMesh& m, Mover& mover, const std::vector<double>& x0, const std::vector<double>& y0,
                       const Floor& floor, const Domain& domain, double area,
                       const std::vector<std::pair<uint32_t, uint32_t>>& bedges) {
  std::size_t back = 0;
  std::vector<uint8_t> tries(m.x.size(), 0);
  std::vector<uint32_t> undo;
  for (;;) {
    m.tri = inside_triangles(m, domain, area, bedges);
    undo.clear();
    for (std::size_t k = 0; k < m.tri.size(); k += 3) {
      if (floor.passes(m, &m.tri[k])) continue;
      const int64_t n = farthest_moved(m, &m.tri[k], x0, y0);
      if (n >= 0) undo.push_back(static_cast<uint32_t>(n));
    }
    if (undo.empty()) return back;
    std::sort(undo.begin(), undo.end());
    undo.erase(std::unique(undo.begin(), undo.end()), undo.end());
    for (uint32_t n : undo) {
      mover.place(n, x0[n], y0[n]);
      if (++tries[n] <= kRetries && mover.attempt(n, tries[n])) continue;
      ++back;  // back where Gmsh had it, it is never the farthest moved again
    }
  }
}

// The floor a body's Gmsh mesh sets: `share` of its smallest altitude, and a quality of
// min(0.5, its lowest); nothing for share 0.
Floor floor_of(const RawMesh& m, double share) {
  Floor f;
  if (share <= 0) return f;
  f.altitude = INFINITY, f.quality = 0.5;
  for (std::size_t k = 0; k < m.tri.size(); k += 3) {
    const uint32_t* v = &m.tri[k];
    f.altitude = std::min(f.altitude, smallest_altitude(m, v));
    f.quality = std::min(f.quality, std::abs(quality_of(m, v)));
  }
  f.altitude *= share;
  return f;
}

}  // namespace

DelaunayReport delaunay_jitter(RawMesh& m, uint64_t seed, uint64_t body, double share, double within) {
  DelaunayReport r;
  const std::vector<double> s = spacing(m);
  const std::vector<uint8_t> boundary = boundary_nodes(m);
  const auto bedges = boundary_edges(m);
  const std::vector<double> x0 = m.x, y0 = m.y;
  const std::vector<uint32_t> t0 = m.tri;
  const double finest = smallest_positive(s), widest = within > 0 ? within * finest : INFINITY;
  const Domain domain(x0, y0, t0, 2.0 * finest);
  const double area = area_of(x0, y0, t0);
  const Floor floor = floor_of(m, share);
  Mover mover(m, s, bedges, domain, seed, body, finest);
  std::size_t interior = 0;
  for (uint32_t n = 0; n < m.x.size(); ++n) {
    if (boundary[n] || s[n] <= 0) continue;
    ++interior;
    if (s[n] <= widest) mover.attempt(n, 0);
    else ++r.coarse;
  }
  r.put_back = keep_floor(m, mover, x0, y0, floor, domain, area, bedges);
  for (uint32_t n = 0; n < m.x.size(); ++n) r.moved += m.x[n] != x0[n] || m.y[n] != y0[n];
  r.kept = interior - r.moved - r.put_back - r.coarse;
  r.min_quality = 1;
  r.min_altitude = INFINITY;
  for (std::size_t k = 0; k < m.tri.size(); k += 3) {
    const uint32_t* v = &m.tri[k];
    r.min_quality = std::min(r.min_quality, quality_of(m, v));
    r.min_altitude = std::min(r.min_altitude, smallest_altitude(m, v));
  }
  return r;
}

}  // namespace shatter
