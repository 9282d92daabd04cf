#include "systems/contact_broadphase/nbs.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace shatter {

std::vector<std::pair<uint32_t, uint32_t>> nbs_candidates(const std::vector<double>& xmin,
                                                          const std::vector<double>& xmax,
                                                          const std::vector<double>& ymin,
                                                          const std::vector<double>& ymax, double buffer) {
  const uint32_t n = static_cast<uint32_t>(xmin.size());
  std::vector<std::pair<uint32_t, uint32_t>> out;
  if (n < 2) return out;
  double ext = 0, cx0 = INFINITY, cy0 = INFINITY, cx1 = -INFINITY, cy1 = -INFINITY;
  std::vector<double> cx(n), cy(n);
  for (uint32_t i = 0; i < n; ++i) {
    ext = std::max({ext, xmax[i] - xmin[i], ymax[i] - ymin[i]});
    cx[i] = 0.5 * (xmin[i] + xmax[i]);
    cy[i] = 0.5 * (ymin[i] + ymax[i]);
    cx0 = std::min(cx0, cx[i]);
    cy0 = std::min(cy0, cy[i]);
    cx1 = std::max(cx1, cx[i]);
    cy1 = std::max(cy1, cy[i]);
  }
  // Boxes grown by the buffer overlap only if their centres are closer than ext + buffer in
  // each direction, hence in the same or a neighbouring cell of that size.
  const double d = ext + buffer;
  const int64_t nx = static_cast<int64_t>((cx1 - cx0) / d) + 1, ny = static_cast<int64_t>((cy1 - cy0) / d) + 1;
  std::vector<int64_t> ix(n), iy(n);
  for (uint32_t i = 0; i < n; ++i) {
    ix[i] = std::min<int64_t>(nx - 1, static_cast<int64_t>((cx[i] - cx0) / d));
    iy[i] = std::min<int64_t>(ny - 1, static_cast<int64_t>((cy[i] - cy0) / d));
  }
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> row_head(static_cast<std::size_t>(ny), kNone), next_row(n, kNone), next_col(n, kNone);
  std::vector<uint32_t> col_cur(static_cast<std::size_t>(nx), kNone), col_below(static_cast<std::size_t>(nx), kNone);
  for (uint32_t i = n; i-- > 0;) {  // push front in descending order: lists ascend
    next_row[i] = row_head[iy[i]];
    row_head[iy[i]] = i;
  }
  auto close = [&](uint32_t a, uint32_t b) {
    return xmin[a] - buffer < xmax[b] && xmin[b] - buffer < xmax[a] && ymin[a] - buffer < ymax[b] &&
           ymin[b] - buffer < ymax[a];
  };
  auto test_list = [&](uint32_t a, uint32_t head) {
    for (uint32_t b = head; b != kNone; b = next_col[b])
      if (close(a, b)) out.emplace_back(std::min(a, b), std::max(a, b));
  };
  // Same cell: every pair once (each triangle against those after it in the cell's list).
  auto fill_columns = [&](uint32_t head, std::vector<uint32_t>& cols) {
    // Build the per-cell lists of one row (push front: each cell's list runs in descending
    // id; the order inside a cell does not matter, the pair list is ordered at the end).
    for (uint32_t i = head; i != kNone; i = next_row[i]) {
      next_col[i] = cols[ix[i]];
      cols[ix[i]] = i;
    }
  };
  auto reset_columns = [&](uint32_t head, std::vector<uint32_t>& cols) {
    for (uint32_t i = head; i != kNone; i = next_row[i]) cols[ix[i]] = kNone;
  };
  for (int64_t r = 0; r < ny; ++r) {
    if (row_head[r] == kNone) {
      if (r > 0) reset_columns(row_head[r - 1], col_below);
      continue;
    }
    fill_columns(row_head[r], col_cur);
    for (uint32_t a = row_head[r]; a != kNone; a = next_row[a]) {
      const int64_t c = ix[a];
      test_list(a, next_col[a]);                          // same cell, after a
      if (c > 0) test_list(a, col_cur[c - 1]);            // left
      if (r > 0) {
        if (c > 0) test_list(a, col_below[c - 1]);        // lower left
        test_list(a, col_below[c]);                       // below
        if (c + 1 < nx) test_list(a, col_below[c + 1]);   // lower right
      }
    }
    if (r > 0) reset_columns(row_head[r - 1], col_below);
    std::swap(col_cur, col_below);  // this row becomes the row below the next one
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
  next.retired_normal_work = S.retired_normal_work;
  next.retired_friction_work = S.retired_friction_work;
  next.searches = S.searches + 1;
  next.refresh = false;
  next.probe_fx = S.probe_fx;
  next.probe_fy = S.probe_fy;
  S = std::move(next);
}

}  // namespace

void nbs_broadphase(const Model& model, State& state, const StepInfo&) {
  auto& S = state.contact;
  if (!S.refresh) {
    // Largest travel since the last search (max is exact in any order: deterministic).
    const auto& x = state.nodes.x;
    const auto& y = state.nodes.y;
    const double travel2 = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, x.size(), kNodeGrain), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double m) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const double dx = x[i] - S.ref_x[i], dy = y[i] - S.ref_y[i];
            m = std::max(m, dx * dx + dy * dy);
          }
          return m;
        },
        [](double a, double b) { return std::max(a, b); });
    const double half = 0.5 * model.contact.buffer;
    if (travel2 <= half * half) return;
  }
  search(model, state);
}

}  // namespace shatter
