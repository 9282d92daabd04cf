#include "engine/setup/mesher.h"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace shatter {

GmshSession::GmshSession() {
  gmsh::initialize(0, nullptr, false);  // read no user configuration
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

namespace {

void set_mesh_options(double mesh_size, double min_size) {
  gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);       // two threads vary run to run
  gmsh::option::setNumber("Mesh.Algorithm", 6);             // Frontal-Delaunay (8 crashes with Box)
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeMax", mesh_size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", min_size);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);
}

// A refinement box: its size inside, the body's outside, growing linearly across the
// refinement's transition layer (Gmsh's Box field).
int box_field(const RefineSpec& r, double outside) {
  const int f = gmsh::model::mesh::field::add("Box");
  gmsh::model::mesh::field::setNumber(f, "VIn", r.size);
  gmsh::model::mesh::field::setNumber(f, "VOut", outside);
  gmsh::model::mesh::field::setNumber(f, "XMin", r.min[0]);
  gmsh::model::mesh::field::setNumber(f, "XMax", r.max[0]);
  gmsh::model::mesh::field::setNumber(f, "YMin", r.min[1]);
  gmsh::model::mesh::field::setNumber(f, "YMax", r.max[1]);
  gmsh::model::mesh::field::setNumber(f, "Thickness", r.transition);
  return f;
}

// The size field: the body's size everywhere, the refinement sizes inside their boxes,
// with a linear transition layer around each box.
void set_size_field(const BodySpec& b) {
  std::vector<double> fields;
  int constant = gmsh::model::mesh::field::add("MathEval");
  gmsh::model::mesh::field::setString(constant, "F", std::to_string(b.mesh_size));
  fields.push_back(constant);
  for (const auto& r : b.refine) fields.push_back(box_field(r, b.mesh_size));
  int mn = gmsh::model::mesh::field::add("Min");
  gmsh::model::mesh::field::setNumbers(mn, "FieldsList", fields);
  gmsh::model::mesh::field::setAsBackgroundMesh(mn);
}

// Outline of the shape, counter-clockwise; arcs are given by their centre.
struct Outline {
  std::vector<Vec2> points;
  std::vector<int> arc_centre;   // per segment i (points[i] -> points[i+1]): -1 line, else index into centres
  std::vector<Vec2> centres;
};

Outline outline_of(const ShapeSpec& s) {
  Outline o;
  auto line = [&](Vec2 p) { o.points.push_back(p); o.arc_centre.push_back(-1); };
  switch (s.type) {
    case ShapeSpec::Type::rectangle:
      line({s.min[0], s.min[1]});
      line({s.max[0], s.min[1]});
      line({s.max[0], s.max[1]});
      line({s.min[0], s.max[1]});
      break;
    case ShapeSpec::Type::polygon: {
      double a2 = 0;
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const Vec2& u = s.points[i];
        const Vec2& w = s.points[(i + 1) % s.points.size()];
        a2 += u[0] * w[1] - w[0] * u[1];
      }
      if (a2 > 0)
        for (const auto& p : s.points) line(p);
      else
        for (auto it = s.points.rbegin(); it != s.points.rend(); ++it) line(*it);
      break;
    }
    case ShapeSpec::Type::impactor: {
      const double tx = s.tip[0], ty = s.tip[1], r = s.radius, hw = s.width / 2;
      const double top = ty + s.height, cy = ty + r;
      o.centres.push_back({tx, cy});
      auto arc = [&](Vec2 p) { o.points.push_back(p); o.arc_centre.push_back(0); };
      arc({tx - r, cy});        // left end of the head, arc to the tip
      arc({tx, ty});            // tip, arc to the right end
      const bool shoulder = hw > r * (1 + 1e-12);
      line({tx + r, cy});
      if (shoulder) line({tx + hw, cy});
      line({tx + hw, top});
      line({tx - hw, top});
      if (shoulder) line({tx - hw, cy});
      break;
    }
    case ShapeSpec::Type::gmsh:
      break;
  }
  return o;
}

RawMesh collect_triangles(const std::vector<int>& surface_tags) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  // getNodes returns nodes in entity order, not tag order: map tags to positions.
  std::unordered_map<std::size_t, std::size_t> where;
  where.reserve(node_tags.size());
  for (std::size_t i = 0; i < node_tags.size(); ++i) where.emplace(node_tags[i], i);

  RawMesh m;
  std::unordered_map<std::size_t, uint32_t> local;
  for (int tag : surface_tags) {
    std::vector<std::size_t> elem_tags, elem_nodes;
    gmsh::model::mesh::getElementsByType(2, elem_tags, elem_nodes, tag);
    for (std::size_t nt : elem_nodes) {
      auto [it, inserted] = local.emplace(nt, static_cast<uint32_t>(m.x.size()));
      if (inserted) {
        auto w = where.find(nt);
        if (w == where.end()) throw std::runtime_error("Gmsh returned an element with an unknown node");
        m.x.push_back(coord[3 * w->second]);
        m.y.push_back(coord[3 * w->second + 1]);
      }
      m.tri.push_back(it->second);
    }
  }
  return m;
}

RawMesh mesh_outline(const BodySpec& b) {
  const Outline o = outline_of(b.shape);
  double min_size = b.mesh_size;
  for (const auto& r : b.refine) min_size = std::min(min_size, r.size);
  set_mesh_options(b.mesh_size, min_size);
  std::vector<int> pts;
  for (const auto& p : o.points) pts.push_back(gmsh::model::geo::addPoint(p[0], p[1], 0.0));
  std::vector<int> ctr;
  for (const auto& c : o.centres) ctr.push_back(gmsh::model::geo::addPoint(c[0], c[1], 0.0));
  std::vector<int> curves;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int a = pts[i], e = pts[(i + 1) % pts.size()];
    curves.push_back(o.arc_centre[i] < 0 ? gmsh::model::geo::addLine(a, e)
                                         : gmsh::model::geo::addCircleArc(a, ctr[o.arc_centre[i]], e));
  }
  int loop = gmsh::model::geo::addCurveLoop(curves);
  int surf = gmsh::model::geo::addPlaneSurface({loop});
  gmsh::model::geo::synchronize();
  set_size_field(b);
  gmsh::model::mesh::generate(2);
  return collect_triangles({surf});
}

RawMesh mesh_file_group(const BodySpec& b) {
  gmsh::open(b.shape.file);
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  std::string names;
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name == b.shape.group) {
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
      return collect_triangles(entities);
    }
    names += (names.empty() ? "" : ", ") + ("\"" + name + "\"");
  }
  throw SceneError(b.pos, "bodies." + b.name + ".shape.group",
                   "no 2D physical group \"" + b.shape.group + "\" in " + b.shape.file +
                       " (groups there: " + (names.empty() ? std::string("none") : names) + ")");
}

// The shape as an OpenCASCADE surface.
int occ_surface(const ShapeSpec& shape) {
  const Outline o = outline_of(shape);
  std::vector<int> pts, ctr, curves;
  for (const auto& p : o.points) pts.push_back(gmsh::model::occ::addPoint(p[0], p[1], 0.0));
  for (const auto& c : o.centres) ctr.push_back(gmsh::model::occ::addPoint(c[0], c[1], 0.0));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int a = pts[i], e = pts[(i + 1) % pts.size()];
    curves.push_back(o.arc_centre[i] < 0 ? gmsh::model::occ::addLine(a, e)
                                         : gmsh::model::occ::addCircleArc(a, ctr[o.arc_centre[i]], e));
  }
  return gmsh::model::occ::addPlaneSurface({gmsh::model::occ::addCurveLoop(curves)});
}

}  // namespace

std::vector<RawMesh> mesh_group(const GmshSession&, const std::vector<const BodySpec*>& bodies) {
  std::vector<RawMesh> out;
  const BodySpec& first = *bodies.front();
  try {
    gmsh::model::add("shatter_group_" + first.name);
    gmsh::vectorpair objects;
    double max_size = 0, min_size = 1e300;
    for (const BodySpec* b : bodies) {
      objects.push_back({2, occ_surface(b->shape)});
      max_size = std::max(max_size, b->mesh_size);
      min_size = std::min(min_size, b->mesh_size);
      for (const auto& r : b->refine) min_size = std::min(min_size, r.size);
    }
    gmsh::vectorpair fragments;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::fragment(objects, {}, fragments, map);
    gmsh::model::occ::synchronize();
    set_mesh_options(max_size, min_size);
    // Size field: per body its size (and refinement boxes) on its surfaces and their
    // boundary curves; the minimum over all, so shared curves take the finer side.
    std::vector<double> fields;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      std::vector<double> faces, edges;
      for (const auto& [dim, tag] : map[i]) {
        faces.push_back(tag);
        gmsh::vectorpair bnd;
        gmsh::model::getBoundary({{dim, tag}}, bnd, false, false, false);
        for (const auto& [cd, ct] : bnd) edges.push_back(std::abs(ct));
      }
      auto restrict_to_body = [&](int inner) {
        const int f = gmsh::model::mesh::field::add("Restrict");
        gmsh::model::mesh::field::setNumber(f, "InField", inner);
        gmsh::model::mesh::field::setNumbers(f, "FacesList", faces);
        gmsh::model::mesh::field::setNumbers(f, "EdgesList", edges);
        fields.push_back(f);
      };
      const int c = gmsh::model::mesh::field::add("MathEval");
      gmsh::model::mesh::field::setString(c, "F", std::to_string(bodies[i]->mesh_size));
      restrict_to_body(c);
      for (const auto& r : bodies[i]->refine) {
        restrict_to_body(box_field(r, bodies[i]->mesh_size));
      }
    }
    const int mn = gmsh::model::mesh::field::add("Min");
    gmsh::model::mesh::field::setNumbers(mn, "FieldsList", fields);
    gmsh::model::mesh::field::setAsBackgroundMesh(mn);
    gmsh::model::mesh::generate(2);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      std::vector<int> tags;
      for (const auto& [dim, tag] : map[i]) tags.push_back(tag);
      out.push_back(collect_triangles(tags));
      if (out.back().triangles() == 0)
        throw SceneError(bodies[i]->pos, "bodies." + bodies[i]->name + ".shape", "meshing produced no triangles");
    }
    gmsh::model::remove();
    gmsh::clear();
  } catch (const SceneError&) {
    gmsh::clear();
    throw;
  } catch (const std::string& e) {
    gmsh::clear();
    throw SceneError(first.pos, "bodies." + first.name + ".shape", "Gmsh failed on an interface group: " + e);
  } catch (const std::exception& e) {
    gmsh::clear();
    throw SceneError(first.pos, "bodies." + first.name + ".shape",
                     std::string("Gmsh failed on an interface group: ") + e.what());
  }
  return out;
}

RawMesh mesh_body(const GmshSession&, const BodySpec& b) {
  RawMesh m;
  try {
    gmsh::model::add("shatter_" + b.name);
    m = b.shape.type == ShapeSpec::Type::gmsh ? mesh_file_group(b) : mesh_outline(b);
    gmsh::model::remove();
    gmsh::clear();
  } catch (const SceneError&) {
    gmsh::clear();
    throw;
  } catch (const std::string& e) {  // Gmsh 4.8 throws std::string
    gmsh::clear();
    throw SceneError(b.pos, "bodies." + b.name + ".shape", "Gmsh failed: " + e);
  } catch (const std::exception& e) {
    gmsh::clear();
    throw SceneError(b.pos, "bodies." + b.name + ".shape", std::string("Gmsh failed: ") + e.what());
  }
  if (m.triangles() == 0)
    throw SceneError(b.pos, "bodies." + b.name + ".shape", "meshing produced no triangles");
  return m;
}

}  // namespace shatter
