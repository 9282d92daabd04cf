// Meshing: areas of the shapes, refinement, .msh import, determinism, locality order.
#include <gtest/gtest.h>

#include <gmsh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "engine/setup/mesher.h"
#include "tests/builders.h"

using namespace shatter;
using namespace shatter::testing;

namespace {
double model_area(const Model& m) {
  return std::accumulate(m.triangles.area0.begin(), m.triangles.area0.end(), 0.0);
}
}  // namespace

// Straight-sided shapes are meshed exactly: the triangle areas sum to the shape's area
// to round-off (1e-12 relative).
TEST(Mesher, RectangleAndPolygonAreasAreExact) {
  World r = world_from(plate_scene(0.1, 0.05, 0.005, 1e-6));
  EXPECT_NEAR(model_area(r.model) / (0.1 * 0.05), 1.0, 1e-12);
  std::string poly = plate_scene(0.1, 0.05, 0.005, 1e-6);
  poly.replace(poly.find("{ type = \"rectangle\""), std::string::npos,
               "{ type = \"polygon\", points = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.02], [0.04, 0.02], [0.04, 0.06], [0.0, 0.06]] }\n");
  World p = world_from(poly);
  EXPECT_NEAR(model_area(p.model) / (0.1 * 0.02 + 0.04 * 0.04), 1.0, 1e-12);
}

// The impactor's head is a semicircle of radius R meshed by chords of length up to about
// h: the area lost is at most pi h^2 / 12 (chord segments of c^3 / (12 R) each, pi R / c of
// them), with 50 % margin for chords somewhat longer than h.
TEST(Mesher, ImpactorAreaWithinChordBound) {
  const double R = 0.04, W = 0.1, H = 0.2, h = 0.004;
  std::string s = plate_scene(0.1, 0.05, h, 1e-6);
  s.replace(s.find("{ type = \"rectangle\""), std::string::npos,
            "{ type = \"impactor\", tip = [0.5, 1.0], width = 0.1, height = 0.2, radius = 0.04 }\n");
  World w = world_from(s);
  const double exact = W * (H - R) + 0.5 * M_PI * R * R;  // body above the head centre, plus the head
  const double a = model_area(w.model);
  EXPECT_LT(a, exact);
  EXPECT_LT(exact - a, 1.5 * M_PI * h * h / 12);
  double ymin = 1e9;
  for (double y : w.model.nodes.y0) ymin = std::min(ymin, y);
  EXPECT_NEAR(ymin, 1.0, 1e-12);  // the tip is the lowest point
}

// A refinement box gives elements of its own size inside: mean area ratio near
// (size / mesh_size)^2 = 1/16, accepted between 1/32 and 1/8 (unstructured meshes).
TEST(Mesher, RefinementBoxHasItsOwnSize) {
  std::string s = plate_scene(0.2, 0.05, 0.008, 1e-6,
                              "[[bodies.refine]]\nmin = [0.08, 0.0]\nmax = [0.12, 0.05]\nsize = 0.002\n");
  World w = world_from(s);
  const auto& T = w.model.triangles;
  double in = 0, out = 0;
  std::size_t nin = 0, nout = 0;
  for (std::size_t t = 0; t < T.size(); ++t) {
    const double cx = (w.model.nodes.x0[T.n0[t]] + w.model.nodes.x0[T.n1[t]] + w.model.nodes.x0[T.n2[t]]) / 3;
    if (cx > 0.085 && cx < 0.115) in += T.area0[t], ++nin;
    if (cx < 0.03 || cx > 0.17) out += T.area0[t], ++nout;
  }
  const double ratio = (in / nin) / (out / nout);
  EXPECT_GT(ratio, 1.0 / 32);
  EXPECT_LT(ratio, 1.0 / 8);
}

// Meshing is reproducible: the same scene twice gives identical tables.
TEST(Mesher, SameSceneGivesIdenticalMesh) {
  const std::string s = plate_scene(0.1, 0.05, 0.002, 1e-6);
  World a = world_from(s), b = world_from(s);
  EXPECT_EQ(a.model.nodes.x0, b.model.nodes.x0);
  EXPECT_EQ(a.model.nodes.y0, b.model.nodes.y0);
  EXPECT_EQ(a.model.triangles.n0, b.model.triangles.n0);
  EXPECT_EQ(a.model.triangles.n2, b.model.triangles.n2);
}

// Locality: after the Morton reordering, a triangle's nodes are close in memory. On a
// 10k-node mesh the mean index spread within a triangle (max - min of its three node
// ids) is far below that of a random numbering (the range of three uniform samples, N/2):
// we require below N/50.
TEST(Mesher, EntitiesAreReorderedForLocality) {
  World w = world_from(plate_scene(0.2, 0.1, 0.0015, 1e-6));
  const auto& T = w.model.triangles;
  const double n = static_cast<double>(w.model.nodes.size());
  ASSERT_GT(n, 8000);
  double spread = 0;
  for (std::size_t t = 0; t < T.size(); ++t) {
    const double a = T.n0[t], b = T.n1[t], c = T.n2[t];
    spread += std::max({a, b, c}) - std::min({a, b, c});
  }
  EXPECT_LT(spread / T.size(), n / 50);
}

// Import of a Gmsh .msh file: each physical group becomes a body of the given area.
TEST(Mesher, MshPhysicalGroupBecomesBody) {
  const std::string file = temp_path("shatter_two_groups.msh");
  {
    GmshSession session;
    gmsh::model::add("two");
    int p1 = gmsh::model::geo::addPoint(0, 0, 0), p2 = gmsh::model::geo::addPoint(0.1, 0, 0);
    int p3 = gmsh::model::geo::addPoint(0.1, 0.05, 0), p4 = gmsh::model::geo::addPoint(0, 0.05, 0);
    int p5 = gmsh::model::geo::addPoint(0.3, 0, 0), p6 = gmsh::model::geo::addPoint(0.3, 0.05, 0);
    int l1 = gmsh::model::geo::addLine(p1, p2), l2 = gmsh::model::geo::addLine(p2, p3);
    int l3 = gmsh::model::geo::addLine(p3, p4), l4 = gmsh::model::geo::addLine(p4, p1);
    int l5 = gmsh::model::geo::addLine(p2, p5), l6 = gmsh::model::geo::addLine(p5, p6);
    int l7 = gmsh::model::geo::addLine(p6, p3);
    int s1 = gmsh::model::geo::addPlaneSurface({gmsh::model::geo::addCurveLoop({l1, l2, l3, l4})});
    int s2 = gmsh::model::geo::addPlaneSurface({gmsh::model::geo::addCurveLoop({l5, l6, l7, -l2})});
    gmsh::model::geo::synchronize();
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {s1}), "left");
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {s2}), "right");
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.01);
    gmsh::model::mesh::generate(2);
    gmsh::write(file);
    gmsh::clear();
  }
  std::string s = plate_scene(0.1, 0.05, 0.01, 1e-6);
  s.replace(s.find("{ type = \"rectangle\""), std::string::npos,
            "{ type = \"gmsh\", file = \"" + file + "\", group = \"right\" }\n");
  World w = world_from(s);
  EXPECT_NEAR(model_area(w.model) / (0.2 * 0.05), 1.0, 1e-12);
  s.replace(s.find("\"right\""), 7, "\"middle\"");
  try {
    world_from(s);
    FAIL() << "a missing group was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("\"left\""), std::string::npos) << e.what();
  }
}

// Bodies that only touch (no interface) are accepted and keep separate nodes.
TEST(Mesher, TouchingBodiesAreAccepted) {
  std::string s = plate_scene(0.1, 0.05, 0.01, 1e-6,
                              "[[bodies]]\nname = \"top\"\nmaterial = \"glass\"\nmesh_size = 0.01\n"
                              "shape = { type = \"rectangle\", min = [0.0, 0.05], max = [0.1, 0.08] }\n");
  World w = world_from(s);
  EXPECT_EQ(w.model.bodies.size(), 2u);
  EXPECT_NEAR(model_area(w.model) / (0.1 * 0.08), 1.0, 1e-12);
}
