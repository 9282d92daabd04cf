#include "engine/setup/builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include <spdlog/fmt/fmt.h>
#include <tbb/task_arena.h>

#include "engine/setup/mass_scaling.h"
#include "engine/core/assembled_step.h"
#include "engine/setup/mesh_delaunay.h"
#include "engine/setup/mesh_jitter.h"
#include "engine/setup/mesher.h"
#include "engine/setup/prestress.h"
#include "engine/setup/reorder.h"
#include "engine/setup/strength.h"
#include "engine/core/state_columns.h"
#include "engine/core/timestep.h"
#include "engine/core/subcycling.h"
#include "systems/internal_force/mooney_rivlin.h"
#include "systems/internal_force/elastic.h"
#include "systems/joint_law/discrete_crack.h"
#include "systems/joint_law/xu_needleman.h"

namespace shatter {

namespace {

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(double x, double y) {
    x0 = std::min(x0, x); y0 = std::min(y0, y); x1 = std::max(x1, x); y1 = std::max(y1, y);
  }
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// Barycentric inside test with a relative tolerance: `strict` excludes the boundary band.
bool inside_triangle(double px, double py, const double X[3], const double Y[3], double tol) {
  const double a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
  const double l0 = ((X[1] - px) * (Y[2] - py) - (X[2] - px) * (Y[1] - py)) / a2;
  const double l1 = ((X[2] - px) * (Y[0] - py) - (X[0] - px) * (Y[2] - py)) / a2;
  const double l2 = 1.0 - l0 - l1;
  return l0 > tol && l1 > tol && l2 > tol;
}

// Uniform grid over the triangles of one body, for point location at build time.
struct TriangleGrid {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::vector<uint32_t>> cells;

  TriangleGrid(const RawMesh& m, const Box& box) {
    const std::size_t nt = m.triangles();
    const double w = box.x1 - box.x0, h = box.y1 - box.y0;
    cell = std::max(std::sqrt(w * h / std::max<std::size_t>(nt, 1)) * 2.0, 1e-12);
    nx = std::max(1, static_cast<int>(std::ceil(w / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(h / cell)));
    x0 = box.x0;
    y0 = box.y0;
    cells.resize(static_cast<std::size_t>(nx) * ny);
    for (uint32_t t = 0; t < nt; ++t) {
      Box b;
      for (int i = 0; i < 3; ++i) b.add(m.x[m.tri[3 * t + i]], m.y[m.tri[3 * t + i]]);
      for (int j = clampy(b.y0); j <= clampy(b.y1); ++j)
        for (int i = clampx(b.x0); i <= clampx(b.x1); ++i) cells[j * nx + i].push_back(t);
    }
  }
  int clampx(double x) const { return std::clamp(static_cast<int>((x - x0) / cell), 0, nx - 1); }
  int clampy(double y) const { return std::clamp(static_cast<int>((y - y0) / cell), 0, ny - 1); }

  // The first triangle (lowest id) containing the point, or -1.
  long locate(const RawMesh& m, double px, double py, double tol) const {
    const auto& c = cells[clampy(py) * nx + clampx(px)];
    long found = -1;
    for (uint32_t t : c) {
      double X[3], Y[3];
      for (int i = 0; i < 3; ++i) {
        X[i] = m.x[m.tri[3 * t + i]];
        Y[i] = m.y[m.tri[3 * t + i]];
      }
      if (inside_triangle(px, py, X, Y, tol) && (found < 0 || t < found)) found = t;
    }
    return found;
  }
};

void orient_counter_clockwise(RawMesh& m) {
  for (std::size_t t = 0; t < m.triangles(); ++t) {
    uint32_t* n = &m.tri[3 * t];
    const double a2 = (m.x[n[1]] - m.x[n[0]]) * (m.y[n[2]] - m.y[n[0]]) -
                      (m.x[n[2]] - m.x[n[0]]) * (m.y[n[1]] - m.y[n[0]]);
    if (a2 < 0) std::swap(n[1], n[2]);
  }
}

struct RawJoint {
  uint32_t i0, i1, j0, j1, ta, tb;
};

// Node splitting for a cracking body: each triangle gets its own three nodes (ids 3t + c)
// and every interior edge becomes a joint between the two triangles that share it. Side
// A is the triangle met first (lower id), with its edge in counter-clockwise order; on
// side B the same edge runs the other way, so j0 = B's end of the edge at i0.
std::vector<RawJoint> split_for_cracking(RawMesh& m) {
  const std::size_t nt = m.triangles();
  std::unordered_map<uint64_t, std::pair<uint32_t, int>> first;
  first.reserve(3 * nt);
  std::vector<RawJoint> joints;
  for (uint32_t t = 0; t < nt; ++t) {
    for (int e = 0; e < 3; ++e) {
      const uint64_t a = m.tri[3 * t + e], b = m.tri[3 * t + (e + 1) % 3];
      const uint64_t key = std::min(a, b) << 32 | std::max(a, b);
      auto [it, inserted] = first.emplace(key, std::make_pair(t, e));
      if (inserted) continue;
      const uint32_t ta = it->second.first;
      const int ea = it->second.second;
      joints.push_back({3 * ta + ea, 3 * ta + (ea + 1) % 3, 3 * t + (e + 1) % 3, 3 * t + e, ta, t});
    }
  }
  RawMesh split;
  split.x.resize(3 * nt);
  split.y.resize(3 * nt);
  split.tri.resize(3 * nt);
  for (uint32_t k = 0; k < 3 * nt; ++k) {
    split.x[k] = m.x[m.tri[k]];
    split.y[k] = m.y[m.tri[k]];
    split.tri[k] = k;
  }
  m = std::move(split);
  return joints;
}

void fill_crack_laws(const SceneSpec& spec, CrackLaws& C) {
  for (const auto& ms : spec.materials) {
    const FractureSpec& f = ms.fracture;
    C.has_fracture.push_back(f.present);
    C.f_t.push_back(f.tensile_strength);
    C.f_s.push_back(f.shear_strength);
    C.g1.push_back(f.fracture_energy);
    C.g2.push_back(f.fracture_energy_shear);
    C.penalty.push_back(f.penalty > 0 ? f.penalty : crack::default_penalty(ms.young));
    C.a.push_back(f.a);
    C.b.push_back(f.b);
    C.c.push_back(f.c);
    const SofteningForm form = f.softening_form == "as_printed" ? SofteningForm::as_printed : SofteningForm::munjiza;
    C.form.push_back(form);
    C.energy_exact.push_back(f.energy == "exact");
    C.pre_peak_share.push_back(f.pre_peak_share);
    C.shear_friction.push_back(f.shear_friction);
    C.flawless_interior.push_back(f.strength.present && f.strength.interior == "flawless");
    C.iz.push_back(f.present ? crack::softening_integral(f.a, f.b, f.c, form) : 0.0);
  }
}

// Interface laws with the consistent characteristic lengths of physics.md section 4.
void fill_interface_laws(const SceneSpec& spec, InterfaceLaws& L) {
  for (const auto& is : spec.interfaces) {
    L.body_a.push_back(is.a);
    L.body_b.push_back(is.b);
    L.f_t.push_back(is.normal_strength);
    L.f_s.push_back(is.shear_strength);
    L.g1.push_back(is.g1c);
    L.g2.push_back(is.g2c);
    const xn::Derived d = xn::prepare(is.normal_strength, is.shear_strength, is.g1c, is.g2c, is.compression_penalty,
                                      is.plastic_limit_normal, is.plastic_limit_shear);
    L.delta_n.push_back(d.delta_n);
    L.delta_s.push_back(d.delta_s);
    L.k_n.push_back(d.k_n);
    L.k_t.push_back(d.k_t);
    L.k_c.push_back(d.k_c);
    L.o_t.push_back(d.o_t);
    L.s_t.push_back(d.s_t);
    L.o_pl.push_back(d.o_pl);
    L.s_pl.push_back(d.s_pl);
  }
}

// Joints along the common boundary of bodies a and b (meshed together, so the boundary
// nodes coincide exactly): side A is a's boundary edge in its counter-clockwise order,
// side B is b's edge with the same end points (running the other way).
std::vector<RawJoint> interface_joints(const RawMesh& a, const RawMesh& b) {
  using Key = std::tuple<double, double, double, double>;
  auto boundary = [](const RawMesh& m) {
    std::map<Key, std::pair<uint32_t, int>> edges;  // directed edge (from, to) -> (triangle, local edge)
    std::map<Key, int> count;
    for (uint32_t t = 0; t < m.triangles(); ++t)
      for (int e = 0; e < 3; ++e) {
        const uint32_t p = m.tri[3 * t + e], q = m.tri[3 * t + (e + 1) % 3];
        edges[{m.x[p], m.y[p], m.x[q], m.y[q]}] = {t, e};
        const bool lo = std::make_pair(m.x[p], m.y[p]) < std::make_pair(m.x[q], m.y[q]);
        ++count[lo ? Key{m.x[p], m.y[p], m.x[q], m.y[q]} : Key{m.x[q], m.y[q], m.x[p], m.y[p]}];
      }
    std::map<Key, std::pair<uint32_t, int>> out;
    for (const auto& [k, te] : edges) {
      const auto& [x0, y0, x1, y1] = k;
      const bool lo = std::make_pair(x0, y0) < std::make_pair(x1, y1);
      if (count[lo ? k : Key{x1, y1, x0, y0}] == 1) out[k] = te;
    }
    return out;
  };
  const auto ea = boundary(a), eb = boundary(b);
  std::vector<RawJoint> joints;
  for (const auto& [k, te] : ea) {
    const auto& [x0, y0, x1, y1] = k;
    auto it = eb.find(Key{x1, y1, x0, y0});
    if (it == eb.end()) continue;
    const auto [ta, e] = te;
    const auto [tb, f] = it->second;
    // b's edge runs from (x1, y1) to (x0, y0): its end node is at i0, its start node at i1.
    joints.push_back({a.tri[3 * ta + e], a.tri[3 * ta + (e + 1) % 3], b.tri[3 * tb + (f + 1) % 3], b.tri[3 * tb + f], ta, tb});
  }
  return joints;
}

void fill_materials(const SceneSpec& spec, Materials& M) {
  for (const auto& ms : spec.materials) {
    M.name.push_back(ms.name);
    M.model.push_back(ms.model == "mooney_rivlin" ? MaterialModel::mooney_rivlin : MaterialModel::elastic);
    M.mu1.push_back(ms.mu1);
    M.mu2.push_back(ms.mu2);
    M.k1.push_back(ms.k1);
    const bool strain = ms.idealisation == "plane_strain";
    const mr::EllipticBounds eb = M.model.back() == MaterialModel::mooney_rivlin
                                      ? mr::elliptic_bounds({ms.mu1, ms.mu2, ms.k1, !strain})
                                      : mr::EllipticBounds{1.0, 1.0};
    M.elliptic_cmin.push_back(eb.cmin);
    M.elliptic_cmax.push_back(eb.cmax);
    M.idealisation.push_back(strain ? Idealisation::plane_strain : Idealisation::plane_stress);
    M.density.push_back(ms.density);
    M.young.push_back(ms.young);
    M.poisson.push_back(ms.poisson);
    const ElasticConstants k = prepare_elastic(ms.young, ms.poisson, ms.density, ms.damping, strain);
    M.lambda.push_back(k.lambda);
    M.mu.push_back(k.mu);
    M.damping.push_back(ms.damping);
    M.viscous_per_h.push_back(k.viscous_per_h);
    M.viscous_lagged_per_h.push_back(k.viscous_per_h);
    M.viscous_midpoint.push_back(0);
    M.failure_stress.push_back(ms.failure_stress);
    M.tri_begin.push_back(0);
    M.tri_end.push_back(0);
  }
}

// Bodies that overlap without an interface are refused: a node or a triangle centroid of
// one body strictly inside a triangle of another (the boundary band of relative width
// 1e-9 is excluded, so bodies that merely touch pass).
void check_overlaps(const SceneSpec& spec, const std::vector<RawMesh>& meshes, const std::vector<Box>& boxes) {
  for (std::size_t b = 0; b < meshes.size(); ++b) {
    for (std::size_t a = 0; a < meshes.size(); ++a) {
      if (a == b || !boxes[a].overlaps(boxes[b])) continue;
      const TriangleGrid grid(meshes[b], boxes[b]);
      const RawMesh& ma = meshes[a];
      auto hit = [&](double px, double py) {
        if (grid.locate(meshes[b], px, py, 1e-9) >= 0)
          throw SceneError(spec.bodies[a].pos, "bodies[" + std::to_string(a) + "]",
                           "body \"" + spec.bodies[a].name + "\" overlaps body \"" + spec.bodies[b].name +
                               "\" near " + fmt::format("({:.6g}, {:.6g})", px, py) +
                               " and no interface joins them");
      };
      for (std::size_t i = 0; i < ma.x.size(); ++i) hit(ma.x[i], ma.y[i]);
      for (std::size_t t = 0; t < ma.triangles(); ++t) {
        const uint32_t* n = &ma.tri[3 * t];
        hit((ma.x[n[0]] + ma.x[n[1]] + ma.x[n[2]]) / 3, (ma.y[n[0]] + ma.y[n[1]] + ma.y[n[2]]) / 3);
      }
    }
  }
}

// What the stages hand on to each other: the bodies' meshes and boxes, the concatenated mesh
// before renumbering, and the renumbering maps.
struct Build {
  std::vector<RawMesh> meshes;
  std::vector<Box> boxes;
  std::vector<double> gx, gy;                // node positions in body order, m
  std::vector<uint32_t> gbody, gtri, tbody;  // node body, triangle nodes (3 per), triangle body
  std::vector<RawJoint> gjoint;              // crack joints, then interface joints
  std::vector<uint32_t> jmat;                // material (crack) or interface id of each joint
  std::size_t n_crack_joints = 0;
  std::vector<uint32_t> node_base, tri_base;  // per body: first node and first triangle
  std::vector<uint32_t> new_id;              // old node id -> Morton-ordered id
  std::vector<uint32_t> tri_new;             // old triangle id -> sorted id
};

void settings(const SceneSpec& spec, Model& M, RunSettings& R) {
  R.scene_file = spec.file;
  R.scene_text = spec.text;
  M.end_time = spec.end_time;
  M.safety = spec.safety;
  R.output.file = spec.output_file;
  R.output.series_every = spec.series_every;
  R.output.frames_every = spec.frames_every;
  R.output.fields = spec.fields;
}

}  // namespace

// Mesh every body (serially: Gmsh is not thread-safe). Bodies joined by interfaces are
// meshed together, so their common boundaries conform.
std::vector<RawMesh> mesh_scene(const SceneSpec& spec) {
  check_memory(spec);  // before Gmsh is asked for a mesh that cannot fit
  const std::size_t nb = spec.bodies.size();
  std::vector<uint32_t> group(nb);
  for (uint32_t b = 0; b < nb; ++b) group[b] = b;
  auto root = [&](uint32_t b) {
    while (group[b] != b) b = group[b];
    return b;
  };
  for (const auto& is : spec.interfaces) {
    const uint32_t ra = root(is.a), rb = root(is.b);
    group[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<RawMesh> meshes(nb);
  GmshSession gmsh;
  for (uint32_t b = 0; b < nb; ++b) {
    if (root(b) != b) continue;
    std::vector<uint32_t> members;
    for (uint32_t c = 0; c < nb; ++c)
      if (root(c) == b) members.push_back(c);
    if (members.size() == 1) {
      meshes[b] = mesh_body(gmsh, spec.bodies[b]);
    } else {
      std::vector<const BodySpec*> specs;
      for (uint32_t c : members) specs.push_back(&spec.bodies[c]);
      std::vector<RawMesh> ms = mesh_group(gmsh, specs);
      for (std::size_t i = 0; i < members.size(); ++i) meshes[members[i]] = std::move(ms[i]);
    }
  }
  return meshes;
}

namespace {

// The bodies' meshes, oriented counter-clockwise and jittered where a body asks (mesh_seed),
// with their bounding boxes.
void take_meshes(const SceneSpec& spec, std::vector<RawMesh> meshes, Build& B) {
  if (meshes.size() != spec.bodies.size())
    throw std::invalid_argument("build_world: " + std::to_string(meshes.size()) + " meshes for " +
                                std::to_string(spec.bodies.size()) + " bodies");
  B.meshes = std::move(meshes);
  for (uint32_t b = 0; b < B.meshes.size(); ++b) {
    RawMesh& m = B.meshes[b];
    orient_counter_clockwise(m);
    if (spec.bodies[b].mesh_seed && spec.bodies[b].mesh_delaunay)
      delaunay_jitter(m, spec.bodies[b].mesh_seed, b, spec.bodies[b].mesh_altitude_floor, spec.bodies[b].mesh_jitter_within);  // engine/setup/mesh_delaunay.h
    else if (spec.bodies[b].mesh_seed)
      jitter_mesh(m, spec.bodies[b].mesh_seed, b);  // engine/setup/mesh_jitter.h
    Box box;
    for (std::size_t i = 0; i < m.x.size(); ++i) box.add(m.x[i], m.y[i]);
    B.boxes.push_back(box);
  }
}

// Concatenate bodies; cracking bodies get their nodes split and joints inserted.
void concatenate(const SceneSpec& spec, Model& M, Build& B) {
  uint32_t tri_base = 0;
  B.node_base.resize(B.meshes.size());
  B.tri_base.resize(B.meshes.size());
  for (uint32_t b = 0; b < B.meshes.size(); ++b) {
    B.node_base[b] = static_cast<uint32_t>(B.gx.size());
    B.tri_base[b] = tri_base;
    M.bodies.name.push_back(spec.bodies[b].name);
    M.bodies.material.push_back(spec.bodies[b].material);
    const uint32_t base = static_cast<uint32_t>(B.gx.size());
    RawMesh& m = B.meshes[b];
    if (M.crack.has_fracture[spec.bodies[b].material]) {
      for (RawJoint j : split_for_cracking(m)) {
        B.gjoint.push_back({base + j.i0, base + j.i1, base + j.j0, base + j.j1, tri_base + j.ta, tri_base + j.tb});
        B.jmat.push_back(spec.bodies[b].material);
      }
    }
    tri_base += static_cast<uint32_t>(m.triangles());
    B.gx.insert(B.gx.end(), m.x.begin(), m.x.end());
    B.gy.insert(B.gy.end(), m.y.begin(), m.y.end());
    B.gbody.insert(B.gbody.end(), m.x.size(), b);
    for (uint32_t n : m.tri) B.gtri.push_back(base + n);
    B.tbody.insert(B.tbody.end(), m.triangles(), b);
  }
  B.n_crack_joints = B.gjoint.size();
}

// The joints of every interface, after the crack joints; an interface without any is refused.
void add_interface_joints(const SceneSpec& spec, Model& M, Build& B) {
  fill_interface_laws(spec, M.interfaces);
  for (uint32_t i = 0; i < spec.interfaces.size(); ++i) {
    const InterfaceSpec& is = spec.interfaces[i];
    std::size_t made = 0;
    for (RawJoint j : interface_joints(B.meshes[is.a], B.meshes[is.b])) {
      B.gjoint.push_back({B.node_base[is.a] + j.i0, B.node_base[is.a] + j.i1, B.node_base[is.b] + j.j0,
                          B.node_base[is.b] + j.j1, B.tri_base[is.a] + j.ta, B.tri_base[is.b] + j.tb});
      B.jmat.push_back(i);
      ++made;
    }
    if (made == 0)
      throw SceneError(is.pos, "interfaces[" + std::to_string(i) + "].between",
                       "bodies \"" + spec.bodies[is.a].name + "\" and \"" + spec.bodies[is.b].name +
                           "\" share no boundary, so the interface has no joints");
  }
}

// Nodes in Morton order.
void number_nodes(Model& M, Build& B) {
  const std::vector<uint32_t> norder = morton_order(B.gx, B.gy);
  B.new_id.resize(norder.size());
  for (uint32_t k = 0; k < norder.size(); ++k) B.new_id[norder[k]] = k;
  const std::size_t nn = norder.size();
  auto& N = M.nodes;
  N.x0.resize(nn); N.y0.resize(nn); N.body.resize(nn); N.mass.assign(nn, 0.0); N.inv_mass.resize(nn);
  for (uint32_t k = 0; k < nn; ++k) {
    N.x0[k] = B.gx[norder[k]];
    N.y0[k] = B.gy[norder[k]];
    N.body[k] = B.gbody[norder[k]];
  }
}

// Triangles sorted by material model, then material (one contiguous range per model and
// per material: an archetype per internal-force system), then by the Morton key of their
// centroid; their reference shape.
void build_triangles(const SceneSpec& spec, Model& M, Build& B) {
  const std::size_t nt = B.tbody.size();
  const auto& gx = B.gx;
  const auto& gy = B.gy;
  const auto& gtri = B.gtri;
  std::vector<double> cx(nt), cy(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    cx[t] = (gx[gtri[3 * t]] + gx[gtri[3 * t + 1]] + gx[gtri[3 * t + 2]]) / 3;
    cy[t] = (gy[gtri[3 * t]] + gy[gtri[3 * t + 1]] + gy[gtri[3 * t + 2]]) / 3;
  }
  std::vector<uint32_t> torder = morton_order(cx, cy);
  auto archetype = [&](uint32_t t) {
    const uint32_t m = spec.bodies[B.tbody[t]].material;
    return std::make_pair(static_cast<int>(M.materials.model[m]), m);
  };
  std::stable_sort(torder.begin(), torder.end(), [&](uint32_t a, uint32_t b) { return archetype(a) < archetype(b); });
  auto& T = M.triangles;
  const auto& N = M.nodes;
  for (auto* v : {&T.n0, &T.n1, &T.n2, &T.material, &T.body}) v->resize(nt);
  for (auto* v : {&T.dm00, &T.dm01, &T.dm10, &T.dm11, &T.area0, &T.h}) v->resize(nt);
  for (uint32_t k = 0; k < nt; ++k) {
    const uint32_t t = torder[k];
    const uint32_t a = B.new_id[gtri[3 * t]], b = B.new_id[gtri[3 * t + 1]], c = B.new_id[gtri[3 * t + 2]];
    T.n0[k] = a; T.n1[k] = b; T.n2[k] = c;
    T.body[k] = B.tbody[t];
    T.material[k] = spec.bodies[B.tbody[t]].material;
    const double d00 = N.x0[b] - N.x0[a], d01 = N.x0[c] - N.x0[a];
    const double d10 = N.y0[b] - N.y0[a], d11 = N.y0[c] - N.y0[a];
    const double det = d00 * d11 - d01 * d10;
    if (!(det > 0))
      throw SceneError(spec.bodies[T.body[k]].pos, "bodies[" + std::to_string(T.body[k]) + "]",
                       "the mesh has a degenerate triangle");
    T.dm00[k] = d11 / det; T.dm01[k] = -d01 / det;
    T.dm10[k] = -d10 / det; T.dm11[k] = d00 / det;
    T.area0[k] = 0.5 * det;
    T.h[k] = std::sqrt(det);  // sqrt(2 A0): the leg of a right isosceles triangle of that area
  }
  B.tri_new.resize(nt);
  for (uint32_t k = 0; k < nt; ++k) B.tri_new[torder[k]] = k;
}

// The node masses (lumped: a third of each triangle's mass to each of its nodes), each
// material's and each model's triangle range, and the flags the schedule reads.
void material_ranges(const SceneSpec& spec, Model& M) {
  const auto& T = M.triangles;
  const auto& N = M.nodes;
  const uint32_t nt = static_cast<uint32_t>(T.size());
  sum_node_masses(M);
  for (uint32_t m = 0; m < M.materials.size(); ++m) {
    auto lo = std::find(T.material.begin(), T.material.end(), m);
    auto hi = std::find_if(lo, T.material.end(), [m](uint32_t v) { return v != m; });
    M.materials.tri_begin[m] = static_cast<uint32_t>(lo - T.material.begin());
    M.materials.tri_end[m] = static_cast<uint32_t>(hi - T.material.begin());
    if (M.materials.damping[m] > 0 && hi > lo) M.any_damping = true;
  }
  const auto first_of = [&](MaterialModel mm) {
    uint32_t k = 0;
    while (k < nt && static_cast<int>(M.materials.model[T.material[k]]) < static_cast<int>(mm)) ++k;
    return k;
  };
  M.elastic_begin = first_of(MaterialModel::elastic);
  M.elastic_end = M.mr_begin = first_of(MaterialModel::mooney_rivlin);
  M.mr_end = first_of(MaterialModel::rigid);
  for (uint32_t m = 0; m < M.materials.size(); ++m)
    if (M.materials.failure_stress[m] > 0) M.any_tearing = true;
  for (uint32_t k = 0; k < N.size(); ++k)
    if (!(N.mass[k] > 0)) throw SceneError(spec.bodies[N.body[k]].pos, "bodies", "a mesh node belongs to no triangle");
}

// Supports: the nodes of the body inside the box (closed, with a tolerance of 1e-9 of
// the body's size so that nodes on a box edge drawn on the geometry are included).
void build_supports(const SceneSpec& spec, const Build& B, Model& M) {
  auto& N = M.nodes;
  const std::size_t nn = N.size();
  std::vector<std::vector<uint32_t>> rows_of(nn);  // scene support rows per node, in scene order
  for (uint32_t r = 0; r < spec.supports.size(); ++r) {
    const auto& sp = spec.supports[r];
    const Box& bb = B.boxes[sp.body];
    const double tol = 1e-9 * std::max(bb.x1 - bb.x0, bb.y1 - bb.y0);
    std::size_t count = 0;
    for (uint32_t k = 0; k < nn; ++k) {
      if (N.body[k] != sp.body) continue;
      if (N.x0[k] < sp.min[0] - tol || N.x0[k] > sp.max[0] + tol || N.y0[k] < sp.min[1] - tol ||
          N.y0[k] > sp.max[1] + tol)
        continue;
      rows_of[k].push_back(r);
      ++count;
    }
    if (count == 0) throw SceneError(sp.pos, "supports[" + std::to_string(r) + "]", "the box selects no node of the body");
  }
  auto& R = M.supports;
  N.constrained.assign(nn, 0);
  R.row_begin.push_back(0);
  for (uint32_t k = 0; k < nn; ++k) {
    if (rows_of[k].empty()) continue;
    N.constrained[k] = 1;
    R.node.push_back(k);
    for (uint32_t r : rows_of[k]) {
      const auto& sp = spec.supports[r];
      R.fix_x.push_back(sp.fix_x);
      R.fix_y.push_back(sp.fix_y);
      R.drive_x.push_back(sp.driven && sp.drive_x);
      R.drive_y.push_back(sp.driven && sp.drive_y);
      R.vx.push_back(sp.velocity[0]);
      R.vy.push_back(sp.velocity[1]);
      R.until.push_back(sp.until);
    }
    R.row_begin.push_back(static_cast<uint32_t>(R.fix_x.size()));
  }
}

// Sensors: the triangle containing the point (any body), and its nearest node.
// Section-force probes: the nodes of the body at or above the section, ascending.
void build_sections(const SceneSpec& spec, Model& M) {
  auto& S = M.sensors;
  const auto& N = M.nodes;
  S.section_offsets.assign(1, 0);
  for (std::size_t i = 0; i < spec.probes.size(); ++i) {
    const ProbeSpec& p = spec.probes[i];
    if (p.kind != ProbeSpec::Kind::section_force) continue;
    const std::size_t before = S.section_nodes.size();
    for (uint32_t k = 0; k < N.size(); ++k)
      if (N.body[k] == p.body && N.y0[k] >= p.above) S.section_nodes.push_back(k);
    if (S.section_nodes.size() == before)
      throw SceneError(p.pos, "probes[" + std::to_string(i) + "].above",
                       fmt::format("no node of body \"{}\" lies at or above y = {:.6g} m", spec.bodies[p.body].name,
                                   p.above));
    S.section_name.push_back(p.name);
    S.section_cutoff.push_back(p.cutoff);
    S.section_offsets.push_back(static_cast<uint32_t>(S.section_nodes.size()));
  }
}

void build_sensors(const SceneSpec& spec, const Build& B, Model& M) {
  const auto& T = M.triangles;
  const auto& N = M.nodes;
  std::vector<TriangleGrid> grids;
  for (std::size_t b = 0; b < B.meshes.size(); ++b) grids.emplace_back(B.meshes[b], B.boxes[b]);
  for (std::size_t i = 0; i < spec.sensors.size(); ++i) {
    const auto& ss = spec.sensors[i];
    long found = -1;
    std::size_t body = 0;
    for (std::size_t b = 0; b < B.meshes.size() && found < 0; ++b) {
      const double tol = 1e-12;
      if (ss.point[0] < B.boxes[b].x0 - tol || ss.point[0] > B.boxes[b].x1 + tol) continue;
      if (ss.point[1] < B.boxes[b].y0 - tol || ss.point[1] > B.boxes[b].y1 + tol) continue;
      found = grids[b].locate(B.meshes[b], ss.point[0], ss.point[1], -1e-9);
      body = b;
    }
    if (found < 0)
      throw SceneError(ss.pos, "sensors[" + std::to_string(i) + "].point",
                       fmt::format("the point ({:.6g}, {:.6g}) lies outside every body", ss.point[0], ss.point[1]));
    const uint32_t t = B.tri_new[B.tri_base[body] + static_cast<uint32_t>(found)];
    uint32_t best = T.n0[t];
    double bd = std::numeric_limits<double>::infinity();
    for (uint32_t n : {T.n0[t], T.n1[t], T.n2[t]}) {
      const double d = std::hypot(N.x0[n] - ss.point[0], N.y0[n] - ss.point[1]);
      if (d < bd) { bd = d; best = n; }
    }
    M.sensors.name.push_back(ss.name);
    M.sensors.px.push_back(ss.point[0]);
    M.sensors.py.push_back(ss.point[1]);
    M.sensors.triangle.push_back(t);
    M.sensors.node.push_back(best);
    M.sensors.quantities.push_back(ss.quantities);
  }
  build_sections(spec, M);
}

// The peak and softening extents and the penalty of every crack joint from its own strengths
// (after assign_strengths); an interface joint's law has no per-joint extents. Per material,
// how many joints took a penalty above the material's to keep the fracture energy exact, and
// how many of them for a drawn strength above the material's own.
void joint_extents(Model& M, std::vector<RaisedPenalty>& raised) {
  auto& J = M.joints;
  const auto& C = M.crack;
  const std::size_t nj = J.size();
  for (auto* v : {&J.penalty, &J.o_p, &J.s_p, &J.o_t, &J.s_t}) v->assign(nj, 0.0);
  raised.assign(M.materials.size(), RaisedPenalty{});
  for (uint32_t m = 0; m < M.materials.size(); ++m) raised[m].material_penalty = C.penalty[m];
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    const uint32_t m = J.material[j];
    const double h0 = J.h0[j];
    const crack::Extents e = crack::extents(C, m, h0, J.f_t[j], J.f_s[j]);
    const double own = crack::extents(C, m, h0).penalty;
    J.penalty[j] = e.penalty;
    J.o_p[j] = e.o_p;
    J.s_p[j] = e.s_p;
    J.o_t[j] = e.o_t;
    J.s_t[j] = e.s_t;
    RaisedPenalty& r = raised[m];
    ++r.joints;
    if (e.penalty > C.penalty[m]) ++r.raised;
    if (e.penalty > own) ++r.drawn;
    r.largest = std::max(r.largest, e.penalty);
  }
}

// Joints: ids mapped to the new node and triangle numbering, the discrete crack joints first
// and then the interface joints (one archetype each), each sorted by the Morton key of its
// midpoint; reference data per joint.
void build_joints(const Build& B, Model& M) {
  const std::size_t nj = B.gjoint.size();
  std::vector<double> mx(nj), my(nj);
  for (std::size_t j = 0; j < nj; ++j) {
    mx[j] = 0.5 * (B.gx[B.gjoint[j].i0] + B.gx[B.gjoint[j].i1]);
    my[j] = 0.5 * (B.gy[B.gjoint[j].i0] + B.gy[B.gjoint[j].i1]);
  }
  std::vector<uint32_t> jorder = morton_order(mx, my);
  const std::size_t n_crack = B.n_crack_joints;
  std::stable_sort(jorder.begin(), jorder.end(), [&](uint32_t a, uint32_t b) { return (a >= n_crack) < (b >= n_crack); });
  auto& J = M.joints;
  for (uint32_t k = 0; k < nj; ++k) {
    const RawJoint& r = B.gjoint[jorder[k]];
    J.i0.push_back(B.new_id[r.i0]);
    J.i1.push_back(B.new_id[r.i1]);
    J.j0.push_back(B.new_id[r.j0]);
    J.j1.push_back(B.new_id[r.j1]);
    J.tri_a.push_back(B.tri_new[r.ta]);
    J.tri_b.push_back(B.tri_new[r.tb]);
    J.material.push_back(B.jmat[jorder[k]]);
    J.h0.push_back(std::hypot(B.gx[r.i1] - B.gx[r.i0], B.gy[r.i1] - B.gy[r.i0]));
  }
  M.crack_begin = 0;
  M.crack_end = static_cast<uint32_t>(n_crack);
  M.xn_begin = M.crack_end;
  M.xn_end = static_cast<uint32_t>(nj);
  M.joint_slot_base = static_cast<uint32_t>(3 * M.triangles.size());
}

// Incidence: node -> its slots, ascending (count, prefix sum, fill). Triangle t owns
// slots 3t..3t+2; joint j owns joint_slot_base + 4j + (i0, i1, j0, j1).
void build_incidence(Model& M) {
  auto& I = M.incidence;
  const auto& T = M.triangles;
  const auto& J = M.joints;
  const uint32_t nt = static_cast<uint32_t>(T.size()), nj = static_cast<uint32_t>(J.size());
  const std::size_t nn = M.nodes.size();
  I.offsets.assign(nn + 1, 0);
  for (uint32_t k = 0; k < nt; ++k)
    for (uint32_t n : {T.n0[k], T.n1[k], T.n2[k]}) ++I.offsets[n + 1];
  for (uint32_t j = 0; j < nj; ++j)
    for (uint32_t n : {J.i0[j], J.i1[j], J.j0[j], J.j1[j]}) ++I.offsets[n + 1];
  for (std::size_t k = 0; k < nn; ++k) I.offsets[k + 1] += I.offsets[k];
  I.slots.resize(3 * nt + 4 * nj);
  std::vector<uint32_t> fill(I.offsets.begin(), I.offsets.end() - 1);
  for (uint32_t k = 0; k < nt; ++k) {
    I.slots[fill[T.n0[k]]++] = 3 * k;
    I.slots[fill[T.n1[k]]++] = 3 * k + 1;
    I.slots[fill[T.n2[k]]++] = 3 * k + 2;
  }
  for (uint32_t j = 0; j < nj; ++j) {
    const uint32_t b = M.joint_slot_base + 4 * j;
    I.slots[fill[J.i0[j]]++] = b;
    I.slots[fill[J.i1[j]]++] = b + 1;
    I.slots[fill[J.j0[j]]++] = b + 2;
    I.slots[fill[J.j1[j]]++] = b + 3;
  }
}

// Contact laws per body pair: a pair's own values, else the [contact] table's, else the
// defaults (the larger Young's modulus; 10 x normal; no friction).
void contact_laws(const SceneSpec& spec, Model& M) {
  auto& C = M.contact;
  const ContactSpec& cs = spec.contact;
  const std::size_t nb = M.bodies.size();
  C.law_of.assign(nb * nb, -1);
  auto add = [&](uint32_t a, uint32_t b, const ContactPairSpec* ps) {
    if (C.law_of[a * nb + b] >= 0) return;
    const double Ea = M.materials.young[M.bodies.material[a]], Eb = M.materials.young[M.bodies.material[b]];
    double pn = ps && ps->normal_penalty > 0 ? ps->normal_penalty : cs.normal_penalty > 0 ? cs.normal_penalty : std::max(Ea, Eb);
    double kt = ps && ps->tangential_penalty > 0 ? ps->tangential_penalty : cs.tangential_penalty > 0 ? cs.tangential_penalty : 10 * pn;
    double mu = ps && ps->friction >= 0 ? ps->friction : cs.friction;
    C.law_of[a * nb + b] = C.law_of[b * nb + a] = static_cast<int32_t>(C.body_a.size());
    C.body_a.push_back(a);
    C.body_b.push_back(b);
    C.normal_penalty.push_back(pn);
    C.tangential_penalty.push_back(kt);
    C.friction.push_back(mu);
  };
  if (cs.present) {
    if (cs.all) {
      for (uint32_t a = 0; a < nb; ++a)
        for (uint32_t b = a; b < nb; ++b)
          if (a != b || M.crack.has_fracture[M.bodies.material[a]]) add(a, b, nullptr);
    } else {
      for (const auto& ps : cs.pairs) add(ps.a, ps.b, &ps);
    }
  }
  C.any = !C.body_a.empty();
  C.bonded.assign(nb * nb, 0);
  for (const auto& is : spec.interfaces) C.bonded[is.a * nb + is.b] = C.bonded[is.b * nb + is.a] = 1;
}

// The triangles that take part in contact, the buffer, each triangle's joints, the probes.
void contact_participants(const SceneSpec& spec, Model& M) {
  auto& C = M.contact;
  const auto& T = M.triangles;
  const auto& J = M.joints;
  const uint32_t nt = static_cast<uint32_t>(T.size()), nj = static_cast<uint32_t>(J.size());
  std::vector<uint8_t> body_in(M.bodies.size(), 0);
  for (std::size_t k = 0; k < C.body_a.size(); ++k) body_in[C.body_a[k]] = body_in[C.body_b[k]] = 1;
  C.capable.assign(nt, 0);
  double hmin = std::numeric_limits<double>::infinity();
  for (uint32_t t = 0; t < nt; ++t) {
    if (!body_in[T.body[t]]) continue;
    C.capable[t] = 1;
    hmin = std::min(hmin, T.h[t]);
  }
  C.buffer = spec.contact.buffer > 0 ? spec.contact.buffer : (std::isfinite(hmin) ? 0.5 * hmin : 0.0);
  C.tri_joints.assign(3 * nt, UINT32_MAX);
  for (uint32_t j = 0; j < nj; ++j)
    for (uint32_t t : {J.tri_a[j], J.tri_b[j]})
      for (int k = 0; k < 3; ++k)
        if (C.tri_joints[3 * t + k] == UINT32_MAX) {
          C.tri_joints[3 * t + k] = j;
          break;
        }
  for (const auto& pr : spec.probes) {
    if (pr.kind != ProbeSpec::Kind::contact_force) continue;
    C.probe_name.push_back(pr.name);
    C.probe_a.push_back(pr.a);
    C.probe_b.push_back(pr.b);
    if (pr.name == spec.stop_probe) M.stop_probe = static_cast<uint32_t>(C.probe_name.size() - 1);
  }
  M.stop_zero_for = spec.stop_zero_for;
}

// A body moving towards another with no contact between them would pass through it: the
// swept boxes (box a + v t, t >= 0, against box b) are refused where they meet.
void check_swept_paths(const SceneSpec& spec, const Build& B, const Model& M) {
  const auto& C = M.contact;
  const uint32_t nb = static_cast<uint32_t>(M.bodies.size());
  for (uint32_t a = 0; a < nb; ++a) {
    const Vec2 v = spec.bodies[a].velocity;
    if (v[0] == 0 && v[1] == 0) continue;
    for (uint32_t b = 0; b < nb; ++b) {
      if (b == a || C.law_of[a * nb + b] >= 0) continue;
      double t0 = 0, t1 = std::numeric_limits<double>::infinity();
      const double lo_a[2] = {B.boxes[a].x0, B.boxes[a].y0}, hi_a[2] = {B.boxes[a].x1, B.boxes[a].y1};
      const double lo_b[2] = {B.boxes[b].x0, B.boxes[b].y0}, hi_b[2] = {B.boxes[b].x1, B.boxes[b].y1};
      for (int d = 0; d < 2 && t0 <= t1; ++d) {
        if (v[d] == 0) {
          if (hi_a[d] <= lo_b[d] || hi_b[d] <= lo_a[d]) t1 = -1;
          continue;
        }
        double e0 = (lo_b[d] - hi_a[d]) / v[d], e1 = (hi_b[d] - lo_a[d]) / v[d];
        if (e0 > e1) std::swap(e0, e1);
        t0 = std::max(t0, e0);
        t1 = std::min(t1, e1);
      }
      if (t0 < t1)
        throw SceneError(spec.velocity_pos[a], "bodies[" + std::to_string(a) + "].velocity",
                         "body \"" + spec.bodies[a].name + "\" moves towards body \"" + spec.bodies[b].name +
                             "\" but no contact pair joins them, so it would pass through; add [contact] with "
                             "pairs = \"all\" or a pair [\"" + spec.bodies[a].name + "\", \"" + spec.bodies[b].name + "\"]");
    }
  }
}

// Selective mass scaling (engine/setup/mass_scaling.h), before the kinetic energy and the step.
void apply_mass_scaling(const SceneSpec& spec, Model& M, MassScalingReport& r) {
  if (!(spec.mass_scaling_step > 0)) return;
  try {
    r = scale_mass(M, spec.mass_scaling_step, spec.mass_scaling_max);
  } catch (const std::runtime_error& e) {
    throw SceneError(spec.mass_scaling_pos, "time.mass_scaling.stable_step", std::string("mass scaling: ") + e.what());
  }
  if (r.exceeded)
    throw SceneError(spec.mass_scaling_pos, "time.mass_scaling.max_added_mass",
                     fmt::format("a stable step of {:.6g} s needs more than max_added_mass = {:.4g} % of the "
                                 "total mass {:.6g} kg/m (after {} rounds: {} triangles, largest factor {:.4g}); "
                                 "ask for a shorter step or allow more",
                                 r.stable_step, 100.0 * spec.mass_scaling_max, r.total_mass, r.rounds, r.triangles,
                                 r.largest_scale));
}

// time.viscous = "midpoint": the elastic materials with damping whose every triangle owns its
// three nodes (no node of theirs belongs to another triangle: jointed bodies) and has no tearing
// stress go to the viscous_midpoint system; the others keep the lagged form, with a warning.
void choose_viscous(const SceneSpec& spec, Model& M, std::vector<std::string>& warnings) {
  if (!spec.viscous_midpoint) return;
  auto& Mat = M.materials;
  const auto& T = M.triangles;
  std::vector<uint32_t> uses(M.nodes.size(), 0);
  for (uint32_t t = 0; t < T.size(); ++t)
    for (const uint32_t k : {T.n0[t], T.n1[t], T.n2[t]}) ++uses[k];
  for (uint32_t m = 0; m < Mat.size(); ++m) {
    if (Mat.model[m] != MaterialModel::elastic || !(Mat.viscous_per_h[m] > 0) || Mat.tri_end[m] == Mat.tri_begin[m])
      continue;
    bool owned = Mat.failure_stress[m] == 0;
    for (uint32_t t = Mat.tri_begin[m]; owned && t < Mat.tri_end[m]; ++t)
      owned = uses[T.n0[t]] == 1 && uses[T.n1[t]] == 1 && uses[T.n2[t]] == 1;
    if (!owned) {
      warnings.push_back("time.viscous = \"midpoint\": material \"" + Mat.name[m] +
                         "\" keeps the lagged damping (its triangles share nodes or it tears)");
      continue;
    }
    Mat.viscous_midpoint[m] = 1;
    Mat.viscous_lagged_per_h[m] = 0.0;
    M.nodes.midpoint.resize(M.nodes.size(), 0);
    for (uint32_t t = Mat.tri_begin[m]; t < Mat.tri_end[m]; ++t)
      for (const uint32_t k : {T.n0[t], T.n1[t], T.n2[t]}) M.nodes.midpoint[k] = 1;
  }
}

// The initial state: every column sized and set to its initial value by the column table
// (engine/core/state_columns.h), then the nodes at their reference positions with their
// bodies' velocities, the contact's reference positions, the derived softening cache and the
// kinetic energy.
void initial_state(const SceneSpec& spec, const Model& M, State& S) {
  allocate_state(M, S);
  const auto& N = M.nodes;
  const std::size_t nn = N.size();
  S.nodes.x = N.x0;
  S.nodes.y = N.y0;
  for (uint32_t k = 0; k < nn; ++k) {
    S.nodes.vx[k] = spec.bodies[N.body[k]].velocity[0];
    S.nodes.vy[k] = spec.bodies[N.body[k]].velocity[1];
  }
  S.contact.ref_x = N.x0;
  S.contact.ref_y = N.y0;
  S.joints.softening.assign(6 * M.joints.size(), 0.0);
  S.joints.unreached = M.joints.flawless;  // empty where no material has a flawless interior
  double ke = 0;
  for (uint32_t k = 0; k < nn; ++k) ke += 0.5 * N.mass[k] * (S.nodes.vx[k] * S.nodes.vx[k] + S.nodes.vy[k] * S.nodes.vy[k]);
  S.kinetic0 = ke;
}

// The stable step estimate: the element bounds (timestep.h), or where the scene asks for it the
// assembled mesh's limit (assembled_step.h), which sets one step gain on every triangle for the
// run's check of the current shapes.
DtEstimate step_estimate(const SceneSpec& spec, Model& M, AssembledLimit& assembled) {
  M.triangles.step_gain.clear();
  DtEstimate e = estimate_stable_dt(M);
  assembled.dt = 0;
  if (!spec.assembled_step) return e;
  assembled = assembled_limit(M);
  assembled.element = e.dt;
  // The gain carries 1e-9 more, so that the check's own element limit (the closed form of
  // timestep.h, equal to rounding) passes the reference shape at safety 1.
  M.triangles.step_gain.assign(M.triangles.size(), assembled.dt / e.dt * (1 + 1e-9));
  e.dt = assembled.dt;
  return e;
}

// The stable step were the crack joints' penalties `penalty` instead (0 where they are the
// joints' own): the element bounds, with the assembled step scaled by its gain over them (a
// second measurement would double the setup's cost).
double step_with_penalties(Model& M, std::vector<double> penalty, const AssembledLimit& assembled) {
  if (penalty == M.joints.penalty) return 0;
  std::swap(penalty, M.joints.penalty);
  std::vector<double> gain = std::move(M.triangles.step_gain);
  const double dt = estimate_stable_dt(M).dt * (assembled.dt > 0 ? assembled.dt / assembled.element : 1.0);
  M.triangles.step_gain = std::move(gain);
  std::swap(penalty, M.joints.penalty);
  return dt;
}

// The time step: safety times the estimate, or the scene's own (refused above the estimate).
// The stable step, and where a joint's penalty was raised the steps its material's own penalty
// and its material's own strength would give (what the exact fracture energy costs).
void set_time_step(const SceneSpec& spec, Model& M, std::string& limiter, SetupReport& report) {
  AssembledLimit& assembled = report.assembled;
  const DtEstimate est = step_estimate(spec, M, assembled);
  M.dt_stable = est.dt;
  // What the exact energy costs: the materials' own penalties, and the penalties of the
  // materials' own strengths (what the drawn strengths add).
  std::vector<double> own(M.joints.penalty.size(), 0.0), undrawn = M.joints.penalty;
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    own[j] = M.crack.penalty[M.joints.material[j]];
    undrawn[j] = crack::extents(M.crack, M.joints.material[j], M.joints.h0[j]).penalty;
  }
  report.dt_unraised = step_with_penalties(M, std::move(own), assembled);
  report.dt_undrawn = step_with_penalties(M, std::move(undrawn), assembled);
  limiter = "triangle " + std::to_string(est.triangle) + " of body \"" +
                 M.bodies.name[M.triangles.body[est.triangle]] + "\"";
  // Subcycling's levels are fixed by dt, so with it "auto" holds the estimate (subcycling.h).
  M.subcycling = spec.subcycling;
  M.dt_auto = spec.dt_auto && spec.subcycling == 0;
  M.dt_held = spec.dt_auto && spec.subcycling > 0;
  if (spec.dt_auto) {
    M.dt = spec.safety * est.dt;
    return;
  }
  if (spec.dt > est.dt)
    throw SceneError(spec.dt_pos, "time.dt",
                     fmt::format("dt = {:.6g} s exceeds the estimated stable step {:.6g} s (limited by {})", spec.dt,
                                 est.dt, limiter));
  M.dt = spec.dt;
}

// A residual stress field: relax to static equilibrium before t = 0 (engine/setup/prestress.h).
void relax(const SceneSpec& spec, World& w, const SetupWatch& watch, int threads) {
  if (w.model.triangles.s0xx.empty()) return;
  RelaxReport r;
  tbb::task_arena arena(std::max(threads, 1));
  arena.execute([&] { r = relax_prestress(w, spec, kRelaxMaxSteps, kRelaxTolerance, true, watch); });
  PrestressReport& P = w.report.relax;
  P.stopped = r.stopped;
  if (r.stopped) return;
  P.steps = r.steps;
  P.first_peak = r.first_peak;
  P.last_peak = r.kinetic_peak;
  P.residual_stress = r.residual_stress;
  P.field_stress = r.field_stress;
  P.converged = r.converged;
  P.newton_iterations = r.newton.iterations;
  P.newton_evaluations = r.newton.evaluations;
  P.newton_residual = r.newton.residual0 > 0 ? r.newton.residual / r.newton.residual0 : 0.0;
  P.newton_seconds = r.newton.seconds;
  P.newton_contact_residual = r.newton.residual0 > 0 ? r.newton.residual_contact / r.newton.residual0 : 0.0;
  P.newton_ties = r.newton.ties;
  P.newton_released = r.newton.released;
  P.newton_converged = r.newton.converged;
  P.newton_used = r.newton_used;
  if (!r.converged)
    w.report.warnings.push_back(fmt::format("residual stress: relaxation to equilibrium did not converge in {} steps "
                                     "(last kinetic energy peak {:.3g} J/m, field energy {:.3g} J/m: a remaining "
                                     "motion of stress amplitude {:.3g} Pa against the field's rms {:.3g} Pa)",
                                     r.steps, r.kinetic_peak, r.prestress_energy, r.residual_stress, r.field_stress));
}

}  // namespace

World build_world(const SceneSpec& spec, const SetupOptions& options) {
  return build_world(spec, mesh_scene(spec), options);
}

std::string viscous_summary(const World& w) {
  const Materials& Mat = w.model.materials;
  std::string names;
  uint32_t triangles = 0;
  for (uint32_t m = 0; m < Mat.size(); ++m) {
    if (!Mat.viscous_midpoint[m]) continue;
    names += (names.empty() ? "\"" : ", \"") + Mat.name[m] + "\"";
    triangles += Mat.tri_end[m] - Mat.tri_begin[m];
  }
  if (names.empty()) return {};
  return fmt::format("viscous damping at the central velocity (time.viscous = \"midpoint\"): {} ({} triangles)", names,
                     triangles);
}

std::string step_bound_summary(const World& w) {
  const AssembledLimit& a = w.report.assembled;
  if (!(a.dt > 0)) return {};
  return fmt::format("stable step of the assembled mesh {:.6g} s (measured: {} power iterations, last change {:.2g}); "
                     "the element bounds give {:.6g} s ({:.3f} times the steps), undamped {:.6g} s",
                     a.dt, a.iterations, a.uncertainty, a.element, a.dt / a.element, a.undamped);
}

std::string penalty_summary(const World& w) {
  std::string out;
  const auto& P = w.report.penalty;
  for (uint32_t m = 0; m < P.size(); ++m) {
    if (!P[m].raised) continue;
    out += fmt::format("{}fracture penalty of material \"{}\": raised in {} of its {} joints, from {:.4g} Pa to at most "
                       "{:.4g} Pa, so that the work before the peak is at most {:.3g} of G (energy = \"exact\"){}",
                       out.empty() ? "" : "\n", w.model.materials.name[m], P[m].raised, P[m].joints,
                       P[m].material_penalty, P[m].largest, w.model.crack.pre_peak_share[m],
                       P[m].drawn ? fmt::format("; {} of them for a drawn strength above the material's own",
                                                P[m].drawn)
                                  : std::string());
  }
  const SetupReport& r = w.report;
  if (r.dt_unraised > 0)
    out += fmt::format("\nstable step {:.6g} s; {:.6g} s with the materials' own penalties ({:.3f} times the steps)",
                       w.model.dt_stable, r.dt_unraised, r.dt_unraised / w.model.dt_stable);
  if (r.dt_undrawn > 0)
    out += fmt::format("; {:.6g} s with the penalties of the materials' own strengths (the draws' exact energy: {:.3f} "
                       "times the steps)", r.dt_undrawn, r.dt_undrawn / w.model.dt_stable);
  return out;
}

// Where the drawn strengths' exact energy shortens the stable step more than twice against the
// materials' own strengths (a stand-in strength for "never breaks" drawn at a huge scale does):
// a warning naming the materials, their strongest draw and largest penalty, and the cheaper ways.
void warn_costly_draws(const Model& M, SetupReport& r) {
  constexpr double kCostly = 2.0;  // times the steps; the beam's scenes cost 1.0-1.3 (README)
  if (!(r.dt_undrawn > kCostly * M.dt_stable)) return;
  std::string names;
  for (uint32_t m = 0; m < r.penalty.size(); ++m) {
    if (!r.penalty[m].drawn) continue;
    double strongest = 0;
    for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
      if (M.joints.material[j] == m) strongest = std::max(strongest, M.joints.f_t[j]);
    names += fmt::format("{}\"{}\" (draws up to {:.4g} Pa, penalties up to {:.4g} Pa)", names.empty() ? "" : ", ",
                         M.materials.name[m], strongest, r.penalty[m].largest);
  }
  r.warnings.push_back(fmt::format(
      "the exact fracture energy of the drawn strengths of {} makes the stable step {:.3g} times shorter than the "
      "materials' own strengths give ({:.4g} s against {:.4g} s); for joints that are only meant not to break, "
      "fracture.energy = \"y_geo\" keeps the given penalty, or a lower strength.scale draws less far",
      names, r.dt_undrawn / M.dt_stable, M.dt_stable, r.dt_undrawn));
}

// The stages, each filling its tables from the scene and what the stages before it left.
World build_world(const SceneSpec& spec, std::vector<RawMesh> meshes, const SetupOptions& options) {
  World w;
  Model& M = w.model;
  Build B;
  settings(spec, M, w.settings);
  check_memory(spec);
  fill_materials(spec, M.materials);
  fill_crack_laws(spec, M.crack);
  take_meshes(spec, std::move(meshes), B);
  check_overlaps(spec, B.meshes, B.boxes);
  concatenate(spec, M, B);
  add_interface_joints(spec, M, B);
  number_nodes(M, B);
  build_triangles(spec, M, B);
  material_ranges(spec, M);
  build_supports(spec, B, M);
  build_sensors(spec, B, M);
  build_joints(B, M);
  assign_strengths(spec, M, w.report.warnings);  // the materials' strengths, or drawn (engine/setup/strength.h)
  joint_extents(M, w.report.penalty);
  assign_prestress(spec, M);  // residual stress of tempered plies (none: nothing assigned)
  build_incidence(M);
  contact_laws(spec, M);
  contact_participants(spec, M);
  mark_flawless(M);  // after the flaw shares and each triangle's joints
  check_swept_paths(spec, B, M);
  M.gravity_x = spec.gravity[0];
  M.gravity_y = spec.gravity[1];
  choose_viscous(spec, M, w.report.warnings);  // before the mass scaling, whose limits it changes
  apply_mass_scaling(spec, M, w.report.mass_scaling);
  initial_state(spec, M, w.state);
  set_time_step(spec, M, w.report.dt_limiter, w.report);
  warn_costly_draws(M, w.report);
  if (options.start == StartState::relaxed)
    relax(spec, w, options.watch, options.threads);
  else
    w.report.relax.from_checkpoint = !M.triangles.s0xx.empty();
  assign_levels(M);  // after the relaxation, which steps without subcycling
  return w;
}

}  // namespace shatter
