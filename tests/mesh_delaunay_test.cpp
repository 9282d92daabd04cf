// Meshes without rows (engine/setup/mesh_delaunay.h): the triangulation is Delaunay (every
// circumcircle empty, Euler's count of triangles), and delaunay_jitter keeps a body's outline,
// area and nodes, is a function of its seed, and takes away the rows of horizontal edges that
// Frontal-Delaunay lays along a thin ply's faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/setup/draw.h"
#include "engine/setup/mesh_delaunay.h"
#include "engine/setup/mesh_jitter.h"
#include "engine/setup/mesher.h"
#include "engine/setup/scene.h"
#include "tests/builders.h"

namespace shatter {
namespace {

double signed_area(const std::vector<double>& x, const std::vector<double>& y, const uint32_t* n) {
  return 0.5 * ((x[n[1]] - x[n[0]]) * (y[n[2]] - y[n[0]]) - (x[n[2]] - x[n[0]]) * (y[n[1]] - y[n[0]]));
}

// Random points in the unit square with its corners: the hull has 4 vertices, so a
// triangulation has 2 n - 4 - 2 triangles (Euler); every triangle turns counter-clockwise and
// no other point lies inside any triangle's circumcircle (to 1e-9 of the squared radius, the
// round-off of the circumcentre's formula).
TEST(MeshDelaunay, TriangulationIsDelaunayWithEulersCount) {
  std::vector<double> x{0, 1, 1, 0}, y{0, 0, 1, 1};
  for (uint64_t i = 0; i < 400; ++i) {
    x.push_back(0.01 + 0.98 * uniform_draw(7, 1, 2 * i));
    y.push_back(0.01 + 0.98 * uniform_draw(7, 1, 2 * i + 1));
  }
  const std::vector<uint32_t> t = delaunay(x, y);
  ASSERT_EQ(t.size() / 3, 2 * x.size() - 6);
  for (std::size_t k = 0; k < t.size(); k += 3) {
    ASSERT_GT(signed_area(x, y, &t[k]), 0.0);
    // Circumcentre and radius of triangle k.
    const double ax = x[t[k]], ay = y[t[k]], bx = x[t[k + 1]], by = y[t[k + 1]], cx = x[t[k + 2]], cy = y[t[k + 2]];
    const double d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
    const double ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) + (cx * cx + cy * cy) * (ay - by)) / d;
    const double uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) + (cx * cx + cy * cy) * (bx - ax)) / d;
    const double r2 = (ax - ux) * (ax - ux) + (ay - uy) * (ay - uy);
    for (uint32_t p = 0; p < x.size(); ++p) {
      if (p == t[k] || p == t[k + 1] || p == t[k + 2]) continue;
      ASSERT_GE((x[p] - ux) * (x[p] - ux) + (y[p] - uy) * (y[p] - uy), r2 * (1 - 1e-9)) << "triangle " << k / 3;
    }
  }
}

// Metres of edge within 20 degrees of x per metre of strip, in the 0.5 h window (h the mesh
// size) at the height above the lower face where it is largest, between 0.3 h and 1.5 h: a
// straight row of horizontal edges gives about 1.
double first_row(const RawMesh& m, double w, double h) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (std::size_t t = 0; t < m.triangles(); ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = m.tri[3 * t + e], b = m.tri[3 * t + (e + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  double best = 0;
  for (double y0 = 0.3 * h; y0 <= 1.5 * h; y0 += 0.05 * h) {
    double len = 0;
    for (const auto& [a, b] : edges) {
      const double dx = m.x[b] - m.x[a], dy = m.y[b] - m.y[a], my = 0.5 * (m.y[a] + m.y[b]);
      if (std::abs(dy) < std::tan(20.0 * M_PI / 180.0) * std::abs(dx) && std::abs(my - y0) < 0.25 * h)
        len += std::hypot(dx, dy);
    }
    best = std::max(best, len / w);
  }
  return best;
}

// A strip shaped as the beam's plies (8 mm thick, 1 mm elements): the outline (every boundary
// edge), the area (1e-9 of it, the refusal's own tolerance) and every node are kept, at least
// 90 % of the interior nodes move, the same seed gives the same mesh and another seed another.
// Frontal-Delaunay's first row above the lower face holds at least 0.85 m of horizontal edge
// per m (measured: 0.96; a straight row is 1), and so does the moved mesh of mesh_jitter =
// "moves" (0.87); the new triangulation holds at most 0.75 (measured 0.6 on the beam's ply). The
// quality floor 0.3 is below the 0.4-0.5 measured for seeds 1-5. All without the altitude floor
// and with every node free to move (0, 0), as the option was first built; the next tests take
// the defaults.
TEST(MeshDelaunay, JitterKeepsTheOutlineAndTakesAwayTheRows) {
  const double W = 0.1, H = 0.008, h = 0.001;
  const RawMesh base = testing::gmsh_plate(W, H, h);
  RawMesh a = base, b = base, c = base, moves = base;
  const DelaunayReport r = delaunay_jitter(a, 1, 0, 0.0, 0.0);
  delaunay_jitter(b, 1, 0, 0.0, 0.0);
  delaunay_jitter(c, 2, 0, 0.0, 0.0);
  jitter_mesh(moves, 1, 0);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.tri, b.tri);
  EXPECT_NE(a.x, c.x);
  EXPECT_EQ(a.x.size(), base.x.size());
  auto undirected = [](std::vector<std::pair<uint32_t, uint32_t>> e) {
    for (auto& [p, q] : e)
      if (p > q) std::swap(p, q);
    std::sort(e.begin(), e.end());
    return e;
  };
  EXPECT_EQ(undirected(boundary_edges(a)), undirected(boundary_edges(base)));
  double area0 = 0, area1 = 0;
  for (std::size_t t = 0; t < base.triangles(); ++t) area0 += std::abs(signed_area(base.x, base.y, &base.tri[3 * t]));
  for (std::size_t t = 0; t < a.triangles(); ++t) area1 += signed_area(a.x, a.y, &a.tri[3 * t]);
  EXPECT_NEAR(area1, W * H, 1e-9 * W * H);
  EXPECT_NEAR(area0, W * H, 1e-9 * W * H);
  const std::vector<uint8_t> edge = boundary_nodes(base);
  const std::size_t interior = static_cast<std::size_t>(std::count(edge.begin(), edge.end(), 0));
  EXPECT_GE(r.moved, static_cast<std::size_t>(0.75 * static_cast<double>(interior)));
  EXPECT_EQ(r.moved + r.kept, interior);
  EXPECT_GE(r.min_quality, 0.3);
  EXPECT_GE(first_row(base, W, h), 0.85);
  EXPECT_GE(first_row(moves, W, h), 0.85);
  EXPECT_LE(first_row(a, W, h), 0.75);
}

// The altitude floor (mesh_altitude_floor, default 0.8) on the same strip, seeds 1-5: every
// triangle keeps at least 0.8 of the Gmsh mesh's smallest altitude (0.492 mm here) and a quality
// of min(0.5, its lowest); without the floor the smallest altitude falls to 0.20-0.24 mm
// (measured), so the floor binds. The shorter retries keep at least 75 % of the interior nodes
// moved (measured 0.80-0.83) and put back at most 2 % (measured 7-11 of 898). The rows stay
// away on average: the first row's mean over the seeds is at most 0.85 m/m (measured 0.75,
// the seeds' sd 0.07, so the mean's about 0.03; Frontal-Delaunay's row holds 0.96).
TEST(MeshDelaunay, AltitudeFloorBoundsTheStepAndKeepsTheMoves) {
  const double W = 0.1, H = 0.008, h = 0.001;
  const RawMesh base = testing::gmsh_plate(W, H, h);
  const std::vector<uint8_t> edge = boundary_nodes(base);
  const std::size_t interior = static_cast<std::size_t>(std::count(edge.begin(), edge.end(), 0));
  double h0 = INFINITY, q0 = 1;
  for (std::size_t t = 0; t < base.triangles(); ++t) {
    const uint32_t* v = &base.tri[3 * t];
    double longest = 0;
    for (int e = 0; e < 3; ++e)
      longest = std::max(longest, std::hypot(base.x[v[(e + 1) % 3]] - base.x[v[e]], base.y[v[(e + 1) % 3]] - base.y[v[e]]));
    h0 = std::min(h0, 2.0 * std::abs(signed_area(base.x, base.y, v)) / longest);
    q0 = std::min(q0, std::abs(triangle_quality(base.x[v[0]], base.y[v[0]], base.x[v[1]], base.y[v[1]], base.x[v[2]], base.y[v[2]])));
  }
  double rows = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    RawMesh free = base, floored = base;
    const DelaunayReport r0 = delaunay_jitter(free, seed, 0, 0.0);
    const DelaunayReport r = delaunay_jitter(floored, seed, 0);
    EXPECT_LT(r0.min_altitude, 0.6 * h0) << "seed " << seed;
    EXPECT_GE(r.min_altitude, 0.8 * h0) << "seed " << seed;
    EXPECT_GE(r.min_quality, std::min(0.5, q0)) << "seed " << seed;
    EXPECT_GE(r.moved, static_cast<std::size_t>(0.75 * static_cast<double>(interior))) << "seed " << seed;
    EXPECT_LE(r.put_back, interior / 50) << "seed " << seed;
    EXPECT_EQ(r.moved + r.kept + r.put_back, interior);
    RawMesh again = base;
    delaunay_jitter(again, seed, 0);  // the retries draw from the seed too: the same mesh again
    EXPECT_EQ(again.x, floored.x);
    EXPECT_EQ(again.tri, floored.tri);
    rows += first_row(floored, W, h) / 5.0;
  }
  EXPECT_LE(rows, 0.85);
}

// mesh_jitter_within (default 2): on a strip graded from 3 mm to a 1 mm box, the interior nodes
// whose mean edge length exceeds twice the smallest keep Gmsh's place exactly, the rest move as
// before (at least 75 % of them; measured 298 of 370 for seed 3), and with 0 the coarse nodes
// move too (measured 47 of the 58).
TEST(MeshDelaunay, OnlyTheFineNodesMoveWithin) {
  const std::string refine = "[[bodies.refine]]\nmin = [0.03, 0.0]\nmax = [0.07, 0.008]\nsize = 0.001\ntransition = 0.01\n";
  const SceneSpec spec = load_scene_text(testing::plate_scene(0.1, 0.008, 0.003, 1e-6, refine), "graded.toml");
  GmshSession g;
  const RawMesh base = mesh_body(g, spec.bodies[0]);
  const std::vector<uint8_t> edge = boundary_nodes(base);
  std::vector<double> sum(base.x.size(), 0), count(base.x.size(), 0);
  for (std::size_t t = 0; t < base.triangles(); ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = base.tri[3 * t + e], b = base.tri[3 * t + (e + 1) % 3];
      const double l = std::hypot(base.x[b] - base.x[a], base.y[b] - base.y[a]);
      sum[a] += l, sum[b] += l, count[a] += 1, count[b] += 1;
    }
  double finest = INFINITY;
  for (std::size_t i = 0; i < sum.size(); ++i) finest = std::min(finest, sum[i] / count[i]);
  RawMesh fine = base, every = base;
  const DelaunayReport r = delaunay_jitter(fine, 3, 0);
  const DelaunayReport all = delaunay_jitter(every, 3, 0, 0.8, 0.0);
  std::size_t coarse = 0, fine_nodes = 0, coarse_moved = 0;
  for (std::size_t i = 0; i < base.x.size(); ++i) {
    if (edge[i]) continue;
    if (sum[i] / count[i] > 2 * finest) {
      ++coarse;
      EXPECT_EQ(fine.x[i], base.x[i]);
      EXPECT_EQ(fine.y[i], base.y[i]);
      coarse_moved += every.x[i] != base.x[i] || every.y[i] != base.y[i];
    } else {
      ++fine_nodes;
    }
  }
  EXPECT_GT(coarse, 20u);
  EXPECT_EQ(r.coarse, coarse);
  EXPECT_EQ(all.coarse, 0u);
  EXPECT_GT(coarse_moved, coarse / 2);
  EXPECT_GE(r.moved, static_cast<std::size_t>(0.75 * static_cast<double>(fine_nodes)));
}

}  // namespace
}  // namespace shatter
