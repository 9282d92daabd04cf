#include "engine/setup/strength.h"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/setup/draw.h"

namespace shatter {

namespace {

uint64_t edge_key(uint32_t a, uint32_t b) { return uint64_t(std::min(a, b)) << 32 | std::max(a, b); }

struct PointKey {
  uint64_t x, y;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y; }
};
struct PointHash {
  std::size_t operator()(const PointKey& k) const { return mix64(k.x ^ mix64(k.y)); }
};
PointKey point_key(double x, double y) {
  PointKey k;
  std::memcpy(&k.x, &x, 8);
  std::memcpy(&k.y, &y, 8);
  return k;
}

bool inside_support(const SceneSpec& spec, uint32_t body, double x, double y) {
  for (const auto& s : spec.supports) {
    if (s.body != body) continue;
    const double tol = 1e-9 * (1.0 + std::abs(s.max[0] - s.min[0]) + std::abs(s.max[1] - s.min[1]));
    if (x >= s.min[0] - tol && x <= s.max[0] + tol && y >= s.min[1] - tol && y <= s.max[1] + tol) return true;
  }
  return false;
}

// |sin| of the angle between joint j's edge and the surface direction (tx, ty).
double surface_sine(const Model& M, uint32_t j, double tx, double ty) {
  const auto& J = M.joints;
  const auto& N = M.nodes;
  const double ux = N.x0[J.i1[j]] - N.x0[J.i0[j]], uy = N.y0[J.i1[j]] - N.y0[J.i0[j]];
  return std::abs(ux * ty - uy * tx) / std::hypot(ux, uy);
}

// The joint at a surface point that takes its flaws (header): the one most nearly normal to
// the surface (the largest c, the first in joint order on a tie), and its c; c 0 where every
// joint there lies along the surface.
std::pair<uint32_t, double> most_normal(const Model& M, const std::vector<uint32_t>& joints, double tx, double ty) {
  std::pair<uint32_t, double> best{0, 0.0};
  for (uint32_t j : joints)
    if (const double c = surface_sine(M, j, tx, ty); c > best.second) best = {j, c};
  return best;
}

// The surface shares of the joints of material m. Drawing (header): each half boundary edge
// goes to the most nearly normal joint at its node, by (l/2) / c^(2m). Not drawing
// (distribution = "fixed", which only marks the surface joints): shared by c^2 / sum c^4
// among all the joints at the node. Returns the surface no joint could take.
double surface_shares(const SceneSpec& spec, const Model& M, uint32_t mat, bool draw, double modulus,
                      std::vector<double>& share) {
  const auto& J = M.joints;
  const auto& T = M.triangles;
  const auto& N = M.nodes;
  std::unordered_set<uint64_t> joint_edges;
  std::unordered_map<PointKey, std::vector<uint32_t>, PointHash> at;  // joints with an end at a point
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    if (J.material[j] != mat) continue;
    joint_edges.insert(edge_key(J.i0[j], J.i1[j]));
    joint_edges.insert(edge_key(J.j0[j], J.j1[j]));
    at[point_key(N.x0[J.i0[j]], N.y0[J.i0[j]])].push_back(j);
    at[point_key(N.x0[J.i1[j]], N.y0[J.i1[j]])].push_back(j);
  }
  double lost = 0;
  for (uint32_t t = 0; t < T.size(); ++t) {
    if (T.material[t] != mat) continue;
    const uint32_t n[3] = {T.n0[t], T.n1[t], T.n2[t]};
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = n[e], b = n[(e + 1) % 3];
      if (joint_edges.count(edge_key(a, b))) continue;
      const double xa = N.x0[a], ya = N.y0[a], xb = N.x0[b], yb = N.y0[b];
      if (inside_support(spec, T.body[t], xa, ya) && inside_support(spec, T.body[t], xb, yb)) continue;
      const double len = std::hypot(xb - xa, yb - ya), tx = (xb - xa) / len, ty = (yb - ya) / len;
      for (const PointKey p : {point_key(xa, ya), point_key(xb, yb)}) {
        auto it = at.find(p);
        if (draw) {
          const auto [best, c] = it == at.end() ? std::pair<uint32_t, double>{0, 0.0} : most_normal(M, it->second, tx, ty);
          if (c > 0)
            share[best] += 0.5 * len / std::pow(c, 2 * modulus);
          else
            lost += 0.5 * len;
          continue;
        }
        double denom = 0;
        std::vector<double> w;
        if (it != at.end())
          for (uint32_t j : it->second) {
            w.push_back(std::pow(surface_sine(M, j, tx, ty), 2.0));
            denom += w.back() * w.back();
          }
        if (!(denom > 0)) {
          lost += 0.5 * len;
          continue;
        }
        for (std::size_t k = 0; k < w.size(); ++k) share[it->second[k]] += 0.5 * len * w[k] / denom;
      }
    }
  }
  return lost;
}

// The area shares: each triangle's area split among its edges that are joints of material m.
void volume_shares(const Model& M, uint32_t mat, std::vector<double>& share) {
  const auto& J = M.joints;
  const auto& T = M.triangles;
  std::vector<uint8_t> edges(T.size(), 0);
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
    if (J.material[j] == mat) ++edges[J.tri_a[j]], ++edges[J.tri_b[j]];
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
    if (J.material[j] == mat)
      share[j] = T.area0[J.tri_a[j]] / edges[J.tri_a[j]] + T.area0[J.tri_b[j]] / edges[J.tri_b[j]];
}

}  // namespace

void mark_flawless(Model& M) {
  auto& J = M.joints;
  const auto& C = M.crack;
  J.flawless.clear();
  J.neighbours.clear();
  if (std::find(C.flawless_interior.begin(), C.flawless_interior.end(), uint8_t{1}) == C.flawless_interior.end()) return;
  const std::size_t nj = J.size();
  J.flawless.assign(nj, 0);
  J.neighbours.assign(4 * nj, kNoJoint);
  const auto& of = M.contact.tri_joints;  // each triangle's joints, ascending, interface joints too
  auto crack = [&](uint32_t k) { return k != UINT32_MAX && k >= M.crack_begin && k < M.crack_end; };
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    const bool flaw = !J.flaw_share.empty() && J.flaw_share[j] > 0;
    J.flawless[j] = C.flawless_interior[J.material[j]] && !flaw;
    int n = 0;
    for (const uint32_t t : {J.tri_a[j], J.tri_b[j]})
      for (int e = 0; e < 3; ++e)
        if (crack(of[3 * t + e]) && of[3 * t + e] != j) J.neighbours[4 * j + n++] = of[3 * t + e];
  }
}

void assign_strengths(const SceneSpec& spec, Model& M, std::vector<std::string>& warnings) {
  auto& J = M.joints;
  const auto& C = M.crack;
  const std::size_t nj = J.size();
  J.f_t.resize(nj);
  J.f_s.resize(nj);
  for (uint32_t j = 0; j < nj; ++j) {
    const uint32_t m = J.material[j];
    const bool crack = j >= M.crack_begin && j < M.crack_end;
    J.f_t[j] = crack ? C.f_t[m] : M.interfaces.f_t[m];
    J.f_s[j] = crack ? C.f_s[m] : M.interfaces.f_s[m];
  }
  J.flaw_share.clear();
  for (uint32_t m = 0; m < spec.materials.size(); ++m) {
    const FractureSpec& f = spec.materials[m].fracture;
    if (!f.present || !f.strength.present) continue;
    const StrengthSpec& st = f.strength;
    if (J.flaw_share.empty()) J.flaw_share.assign(nj, 0.0);
    // "fixed" draws nothing: the shares only mark the surface joints (a share is positive for
    // every joint not parallel to the surface, whatever the modulus).
    const bool draw = st.distribution == "weibull";
    const double lost =
        st.flaws == "surface" ? surface_shares(spec, M, m, draw, st.modulus, J.flaw_share) : 0.0;
    if (st.flaws == "volume") volume_shares(M, m, J.flaw_share);
    double total = 0;
    uint64_t rank = 0;
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
      if (J.material[j] != m || !(J.flaw_share[j] > 0)) continue;
      total += J.flaw_share[j];
      if (!draw) continue;
      const double u = uniform_draw(st.seed, m, rank++);
      J.f_t[j] = st.scale * std::pow(st.reference / J.flaw_share[j], 1.0 / st.modulus) * std::pow(-std::log(u), 1.0 / st.modulus);
      J.f_s[j] = J.f_t[j] * (f.shear_strength / f.tensile_strength);
    }
    if (lost > 1e-3 * (total + lost))
      warnings.push_back(fmt::format(
          "material \"{}\": {:.4g} m of its {:.4g} m of surface meet no joint (corners of a single triangle), so "
          "their flaws are not drawn; refine the mesh there if the corners matter",
          spec.materials[m].name, lost, total + lost));
  }
}

std::string strength_summary(const Model& M) {
  std::string out;
  const auto& J = M.joints;
  if (J.flaw_share.empty()) return out;
  for (uint32_t m = 0; m < M.materials.size(); ++m) {
    std::size_t n = 0;
    double share = 0, lo = INFINITY, hi = -INFINITY, sum = 0;
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
      if (J.material[j] == m && J.flaw_share[j] > 0) {
        ++n;
        share += J.flaw_share[j];
        lo = std::min(lo, J.f_t[j]);
        hi = std::max(hi, J.f_t[j]);
        sum += J.f_t[j];
      }
    if (n && lo == hi)  // distribution = "fixed"
      out += fmt::format("{}material \"{}\": {} surface joints (share {:.6g} in all) keep {:.4g} Pa",
                         out.empty() ? "" : "\n", M.materials.name[m], n, share, lo);
    else if (n)
      out += fmt::format("{}material \"{}\": {} joints draw their strength (flaw share {:.6g} in all), weakest {:.4g} Pa, "
                         "mean {:.4g} Pa",
                         out.empty() ? "" : "\n", M.materials.name[m], n, share, lo, sum / static_cast<double>(n));
  }
  return out;
}

}  // namespace shatter
