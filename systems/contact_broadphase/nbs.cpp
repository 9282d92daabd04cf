#include "systems/contact_broadphase/nbs.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>

namespace shatter {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
using PairList = std::vector<std::pair<uint32_t, uint32_t>>;

struct Boxes {
  const std::vector<double>&xmin, &xmax, &ymin, &ymax;
  std::vector<double> cx, cy;  // centres
};

// Per-triangle scratch of the search (indexed by triangle; a triangle is in one row and one
// cell list at a time).
struct Scratch {
  std::vector<int64_t> ix, iy;
  std::vector<uint32_t> next_row, next_col;
};

// One level: the `primary` triangles (one size class, listed ascending) against each other
// and against the `secondary` ones (every smaller class, ascending), in square cells of side
// d. A pair closer than the buffer has centres closer than d in each direction, so in the
// same or a neighbouring cell. Primaries meet each other once (the same cell after a, and the
// left, lower-left, lower and lower-right cells); each primary meets the secondaries of all
// nine cells around it, so every primary-secondary pair is met once too.
void search_level(const Boxes& B, const std::vector<uint32_t>& primary, const std::vector<uint32_t>& secondary, double d,
                  double buffer, Scratch& S, PairList& out) {
  double cx0 = INFINITY, cy0 = INFINITY, cx1 = -INFINITY, cy1 = -INFINITY;
  for (const auto* list : {&primary, &secondary})
    for (uint32_t i : *list) {
      cx0 = std::min(cx0, B.cx[i]);
      cy0 = std::min(cy0, B.cy[i]);
      cx1 = std::max(cx1, B.cx[i]);
      cy1 = std::max(cy1, B.cy[i]);
    }
  const int64_t nx = static_cast<int64_t>((cx1 - cx0) / d) + 1, ny = static_cast<int64_t>((cy1 - cy0) / d) + 1;
  std::vector<uint32_t> prow(static_cast<std::size_t>(ny), kNone), srow(static_cast<std::size_t>(ny), kNone);
  auto place = [&](const std::vector<uint32_t>& list, std::vector<uint32_t>& row_head) {
    for (uint32_t i : list) {
      S.ix[i] = std::min<int64_t>(nx - 1, static_cast<int64_t>((B.cx[i] - cx0) / d));
      S.iy[i] = std::min<int64_t>(ny - 1, static_cast<int64_t>((B.cy[i] - cy0) / d));
    }
    for (std::size_t k = list.size(); k-- > 0;) {  // push front in descending order: rows ascend
      const uint32_t i = list[k];
      S.next_row[i] = row_head[S.iy[i]];
      row_head[S.iy[i]] = i;
    }
  };
  place(primary, prow);
  place(secondary, srow);
  auto close = [&](uint32_t a, uint32_t b) {
    return B.xmin[a] - buffer < B.xmax[b] && B.xmin[b] - buffer < B.xmax[a] && B.ymin[a] - buffer < B.ymax[b] &&
           B.ymin[b] - buffer < B.ymax[a];
  };
  auto test_list = [&](uint32_t a, uint32_t head) {
    for (uint32_t b = head; b != kNone; b = S.next_col[b])
      if (close(a, b)) out.emplace_back(std::min(a, b), std::max(a, b));
  };
  // The cell lists of one row (push front: each cell's list runs in descending id; the order
  // inside a cell does not matter, the pair list is ordered at the end), and their reset by
  // walking the row again, never by looping over cells.
  auto fill = [&](uint32_t head, std::vector<uint32_t>& cols) {
    for (uint32_t i = head; i != kNone; i = S.next_row[i]) {
      S.next_col[i] = cols[S.ix[i]];
      cols[S.ix[i]] = i;
    }
  };
  auto reset = [&](uint32_t head, std::vector<uint32_t>& cols) {
    for (uint32_t i = head; i != kNone; i = S.next_row[i]) cols[S.ix[i]] = kNone;
  };
  const std::size_t w = static_cast<std::size_t>(nx);
  std::vector<uint32_t> p_cur(w, kNone), p_below(w, kNone);
  // Secondaries of the rows below, at and above the current one.
  std::vector<uint32_t> s_below(w, kNone), s_cur(w, kNone), s_above(w, kNone);
  const bool any_secondary = !secondary.empty();
  if (any_secondary) {
    fill(srow[0], s_cur);
    if (ny > 1) fill(srow[1], s_above);
  }
  for (int64_t r = 0; r < ny; ++r) {
    if (prow[r] != kNone) {
      fill(prow[r], p_cur);
      for (uint32_t a = prow[r]; a != kNone; a = S.next_row[a]) {
        const int64_t c = S.ix[a];
        test_list(a, S.next_col[a]);                       // same cell, after a
        if (c > 0) test_list(a, p_cur[c - 1]);             // left
        if (r > 0) {
          if (c > 0) test_list(a, p_below[c - 1]);         // lower left
          test_list(a, p_below[c]);                        // below
          if (c + 1 < nx) test_list(a, p_below[c + 1]);    // lower right
        }
        if (any_secondary)
          for (const auto* row : {&s_below, &s_cur, &s_above})
            for (int64_t k = std::max<int64_t>(0, c - 1); k <= std::min<int64_t>(nx - 1, c + 1); ++k)
              test_list(a, (*row)[k]);
      }
    }
    if (r > 0) reset(prow[r - 1], p_below);
    std::swap(p_cur, p_below);  // this row becomes the row below the next one
    if (any_secondary) {
      if (r > 0) reset(srow[r - 1], s_below);
      std::swap(s_below, s_cur);  // the rows move down by one: below <- current <- above
      std::swap(s_cur, s_above);
      if (r + 2 < ny) fill(srow[r + 2], s_above);
    }
  }
}

}  // namespace

std::vector<std::pair<uint32_t, uint32_t>> nbs_candidates(const std::vector<double>& xmin,
                                                          const std::vector<double>& xmax,
                                                          const std::vector<double>& ymin,
                                                          const std::vector<double>& ymax, double buffer) {
  const uint32_t n = static_cast<uint32_t>(xmin.size());
  PairList out;
  if (n < 2) return out;
  Boxes B{xmin, xmax, ymin, ymax, std::vector<double>(n), std::vector<double>(n)};
  std::vector<double> ext(n);
  double emin = INFINITY, emax = 0, cx0 = INFINITY, cy0 = INFINITY, cx1 = -INFINITY, cy1 = -INFINITY;
  for (uint32_t i = 0; i < n; ++i) {
    ext[i] = std::max(xmax[i] - xmin[i], ymax[i] - ymin[i]);
    B.cx[i] = 0.5 * (xmin[i] + xmax[i]);
    B.cy[i] = 0.5 * (ymin[i] + ymax[i]);
    emin = std::min(emin, ext[i]);
    emax = std::max(emax, ext[i]);
    cx0 = std::min(cx0, B.cx[i]);
    cy0 = std::min(cy0, B.cy[i]);
    cx1 = std::max(cx1, B.cx[i]);
    cy1 = std::max(cy1, B.cy[i]);
  }
  // Cells never finer than 2^-16 of the extent of the centres (a larger cell only adds
  // tests), so a level of a few tiny triangles holds at most 65,536 columns and rows.
  const double coarsest = std::max(cx1 - cx0, cy1 - cy0) * 0x1p-16;
  // Size classes: class k holds the extents in (base 2^(k-1), base 2^k], base the smallest
  // extent (at least 2^-30 of the largest), class 0 everything up to base. One class, as on
  // a uniform mesh, is the plain search in cells of the largest extent plus the buffer;
  // a graded mesh (a fine zone beside coarse parts) is searched class by class, each in
  // cells of its own largest extent, so fine triangles never share a coarse cell.
  const double base = std::max(emin, emax * 0x1p-30);
  std::vector<int> cls(n, 0);
  int top = 0;
  for (uint32_t i = 0; i < n; ++i) {
    int k = 0;
    for (double lim = base; lim < ext[i]; lim *= 2.0) ++k;
    cls[i] = k;
    top = std::max(top, k);
  }
  std::vector<std::vector<uint32_t>> members(static_cast<std::size_t>(top) + 1);
  std::vector<double> class_ext(static_cast<std::size_t>(top) + 1, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    members[cls[i]].push_back(i);
    class_ext[cls[i]] = std::max(class_ext[cls[i]], ext[i]);
  }
  // Levels, ascending: a class is searched with the next larger one (in its cells) when it
  // holds at most a quarter as many boxes: a few small boxes in larger cells cost little,
  // and a level of their own would make every box of the next class read nine cell lists.
  std::vector<std::vector<uint32_t>> levels;
  std::vector<double> level_ext;
  for (int k = 0; k <= top; ++k) {
    if (members[k].empty()) continue;
    if (!levels.empty() && 4 * levels.back().size() <= members[k].size()) {
      std::vector<uint32_t> merged(levels.back().size() + members[k].size());
      std::merge(levels.back().begin(), levels.back().end(), members[k].begin(), members[k].end(), merged.begin());
      levels.back().swap(merged);
      level_ext.back() = class_ext[k];
    } else {
      levels.push_back(std::move(members[k]));
      level_ext.push_back(class_ext[k]);
    }
  }
  Scratch S{std::vector<int64_t>(n), std::vector<int64_t>(n), std::vector<uint32_t>(n, kNone),
            std::vector<uint32_t>(n, kNone)};
  std::vector<uint32_t> smaller;  // every level below the current one, ascending
  for (std::size_t k = 0; k < levels.size(); ++k) {
    search_level(B, levels[k], smaller, std::max(level_ext[k] + buffer, coarsest), buffer, S, out);
    if (k + 1 == levels.size()) break;
    std::vector<uint32_t> merged(smaller.size() + levels[k].size());
    std::merge(smaller.begin(), smaller.end(), levels[k].begin(), levels[k].end(), merged.begin());
    smaller.swap(merged);
  }
  // Order the pairs by (a, b) in linear time: bucket by a (count, prefix sum, fill), then
  // sort each bucket's few b (a triangle has a bounded number of neighbours).
  std::vector<uint32_t> start(n + 1, 0);
  for (const auto& pr : out) ++start[pr.first + 1];
  for (uint32_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<uint32_t> second(out.size()), fill(start.begin(), start.end() - 1);
  for (const auto& pr : out) second[fill[pr.first]++] = pr.second;
  for (uint32_t i = 0; i < n; ++i) std::sort(second.begin() + start[i], second.begin() + start[i + 1]);
  for (uint32_t i = 0, k = 0; i < n; ++i)
    for (uint32_t j = start[i]; j < start[i + 1]; ++j) out[k++] = {i, second[j]};
  return out;
}

bool contact_active(const Model& model, const State& state, uint32_t a, uint32_t b) {
  const auto& T = model.triangles;
  const uint32_t na[3] = {T.n0[a], T.n1[a], T.n2[a]}, nb[3] = {T.n0[b], T.n1[b], T.n2[b]};
  for (uint32_t u : na)
    for (uint32_t v : nb)
      if (u == v) return false;
  for (int k = 0; k < 3; ++k) {  // joined by an intact joint (glass or interface)
    const uint32_t j = model.contact.tri_joints[3 * a + k];
    if (j == UINT32_MAX) continue;
    const auto& J = model.joints;
    if ((J.tri_a[j] == b || J.tri_b[j] == b) && !state.joints.broken[j]) return false;
  }
  // Bodies that only touch interact from the start. Within a cracking body, and across an
  // interface, the triangles are held in place by intact joints: a pair is processed once a
  // joint next to one of them has broken (before that they cannot overlap).
  const std::size_t nbody = model.bodies.size();
  if (T.body[a] != T.body[b] && !model.contact.bonded[T.body[a] * nbody + T.body[b]]) return true;
  return state.events.tri_broken[a] || state.events.tri_broken[b];
}

namespace {

// ContactState::watch from the alive contact-capable triangles.
std::vector<double> watched_nodes(const Model& model, const State& state) {
  const auto& T = model.triangles;
  std::vector<double> w(model.nodes.size(), 0.0);
  for (uint32_t t = 0; t < T.size(); ++t)
    if (model.contact.capable[t] && state.triangles.alive[t]) w[T.n0[t]] = w[T.n1[t]] = w[T.n2[t]] = 1.0;
  return w;
}

void search(const Model& model, State& state) {
  const auto& T = model.triangles;
  const auto& C = model.contact;
  auto& S = state.contact;
  const auto& x = state.nodes.x;
  const auto& y = state.nodes.y;
  std::vector<uint32_t> ids;
  std::vector<double> x0, x1, y0, y1;
  for (uint32_t t = 0; t < T.size(); ++t) {
    if (!C.capable[t] || !state.triangles.alive[t]) continue;
    ids.push_back(t);
    const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
    x0.push_back(std::min({x[n[0]], x[n[1]], x[n[2]]}));
    x1.push_back(std::max({x[n[0]], x[n[1]], x[n[2]]}));
    y0.push_back(std::min({y[n[0]], y[n[1]], y[n[2]]}));
    y1.push_back(std::max({y[n[0]], y[n[1]], y[n[2]]}));
  }
  const auto cand = nbs_candidates(x0, x1, y0, y1, C.buffer);
  const std::size_t nbody = model.bodies.size();
  std::vector<uint32_t> na, nb2, law;
  for (const auto& [i, k] : cand) {
    const uint32_t a = ids[i], b = ids[k];
    const int32_t l = C.law_of[T.body[a] * nbody + T.body[b]];
    if (l < 0 || !contact_active(model, state, a, b)) continue;
    na.push_back(a);
    nb2.push_back(b);
    law.push_back(static_cast<uint32_t>(l));
  }
  // Merge with the old list (both sorted by (a, b)): persisting pairs keep their state.
  ContactState next;
  const std::size_t m = na.size();
  next.a = na;
  next.b = nb2;
  next.law = law;
  next.fx.assign(6 * m, 0.0);
  next.fy.assign(6 * m, 0.0);
  next.ffx.assign(6 * m, 0.0);
  next.ffy.assign(6 * m, 0.0);
  next.slip.assign(m, 0.0);
  next.normal_work.assign(m, 0.0);
  next.friction_work.assign(m, 0.0);
  next.spring_energy.assign(m, 0.0);
  next.touching.assign(m, 0);
  next.quiet.assign(m, 1);  // a new pair's columns are all +0
  std::size_t o = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const uint64_t key = (static_cast<uint64_t>(na[k]) << 32) | nb2[k];
    while (o < S.a.size() && ((static_cast<uint64_t>(S.a[o]) << 32) | S.b[o]) < key) {
      S.retired_normal_work += S.normal_work[o];
      S.retired_friction_work += S.friction_work[o];
      ++o;
    }
    if (o < S.a.size() && ((static_cast<uint64_t>(S.a[o]) << 32) | S.b[o]) == key) {
      for (int s = 0; s < 6; ++s) {
        next.fx[6 * k + s] = S.fx[6 * o + s];
        next.fy[6 * k + s] = S.fy[6 * o + s];
        next.ffx[6 * k + s] = S.ffx[6 * o + s];
        next.ffy[6 * k + s] = S.ffy[6 * o + s];
      }
      next.slip[k] = S.slip[o];
      next.normal_work[k] = S.normal_work[o];
      next.friction_work[k] = S.friction_work[o];
      next.spring_energy[k] = S.spring_energy[o];
      next.touching[k] = S.touching[o];
      next.quiet[k] = S.quiet[o];
      ++o;
    }
  }
  for (; o < S.a.size(); ++o) {
    S.retired_normal_work += S.normal_work[o];
    S.retired_friction_work += S.friction_work[o];
  }
  // Incidence: node -> its contact slots, ascending (count, prefix sum, fill).
  const std::size_t nn = model.nodes.size();
  next.offsets.assign(nn + 1, 0);
  auto slot_node = [&](std::size_t k, int s) {
    const uint32_t t = s < 3 ? na[k] : nb2[k];
    const int c = s % 3;
    return c == 0 ? T.n0[t] : c == 1 ? T.n1[t] : T.n2[t];
  };
  for (std::size_t k = 0; k < m; ++k)
    for (int s = 0; s < 6; ++s) ++next.offsets[slot_node(k, s) + 1];
  for (std::size_t i = 0; i < nn; ++i) next.offsets[i + 1] += next.offsets[i];
  next.slots.resize(6 * m);
  std::vector<uint32_t> fill(next.offsets.begin(), next.offsets.end() - 1);
  for (std::size_t k = 0; k < m; ++k)
    for (int s = 0; s < 6; ++s) next.slots[fill[slot_node(k, s)]++] = static_cast<uint32_t>(6 * k + s);
  next.ref_x = state.nodes.x;
  next.ref_y = state.nodes.y;
  next.watch = watched_nodes(model, state);
  next.retired_normal_work = S.retired_normal_work;
  next.retired_friction_work = S.retired_friction_work;
  next.searches = S.searches + 1;
  next.refresh = false;
  next.probe_fx = S.probe_fx;
  next.probe_fy = S.probe_fy;
  next.probe_peak_run = S.probe_peak_run;
  next.probe_peak = S.probe_peak;
  S = std::move(next);
}

}  // namespace

void nbs_broadphase(const Model& model, State& state, const StepInfo&) {
  auto& S = state.contact;
  if (!S.refresh) {
    if (S.watch.size() != state.nodes.x.size()) S.watch = watched_nodes(model, state);
    // Largest travel of a watched node since the last search (max is exact in any order:
    // deterministic).
    const auto& x = state.nodes.x;
    const auto& y = state.nodes.y;
    const auto& w = S.watch;
    const double travel2 = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, x.size(), kNodeGrain), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double m) {
          // Four running maxima, not one: a chain of dependent max instructions was the loop's
          // bound. The largest of them is the same value.
          auto travel2 = [&](std::size_t i) {
            const double dx = x[i] - S.ref_x[i], dy = y[i] - S.ref_y[i];
            return w[i] * (dx * dx + dy * dy);
          };
          double q[4] = {m, m, m, m};
          std::size_t i = r.begin();
          for (; i + 4 <= r.end(); i += 4)
            for (int l = 0; l < 4; ++l) q[l] = std::max(q[l], travel2(i + l));
          for (; i != r.end(); ++i) q[0] = std::max(q[0], travel2(i));
          return std::max(std::max(q[0], q[1]), std::max(q[2], q[3]));
        },
        [](double a, double b) { return std::max(a, b); },
        tbb::static_partitioner());  // each thread the same half of the nodes every step (engine/core/parts.h)
    const double half = 0.5 * model.contact.buffer;
    if (travel2 <= half * half) return;
  }
  search(model, state);
}

}  // namespace shatter
