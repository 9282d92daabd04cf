#pragma once
// Meshes without rows: a body's `mesh_seed = N` with `mesh_jitter = "delaunay"` moves every
// interior node of its Gmsh mesh by a random vector, uniform in a disc of half the node's mean
// edge length (drawn from N, the body and the node), and triangulates the nodes anew (Delaunay,
// Bowyer-Watson). Frontal-Delaunay meshes a thin ply in layers: rows of horizontal edges at
// every element height, along which a crack runs without turning (docs/results/band-mode.md);
// `mesh_jitter = "moves"` (the default, engine/setup/mesh_jitter.h) moves nodes by 0.3 of the
// shortest edge and keeps the connectivity, so the rows stay, wavy.
//
// A move is kept only if the node stays inside the body, at least 0.5 of its spacing from
// every node (moved or not yet) and outside the circle on every boundary edge as diameter (so
// that every boundary edge is a Delaunay edge and the outline, the interfaces to bodies
// meshed together and the area are kept); else the node stays. Boundary nodes never move.
// Deterministic per seed: nodes are visited in order and the triangulation inserts them in a
// fixed order. The result is refused (std::runtime_error) if a boundary edge or the area was
// lost, which the rules above prevent.
//
// The altitude floor bounds the stable step: after the triangulation, every triangle whose
// smallest altitude is below `floor` times the smallest altitude the Gmsh mesh had at its three
// nodes gets its farthest-moved node put back where Gmsh had it, and the nodes are triangulated
// again, until no triangle is below (each pass puts at least one node back, so it ends). The
// element's stable step goes with its smallest altitude, so the body's step is then at least
// about `floor` times Gmsh's (body key `mesh_altitude_floor`, default 0.8; 0 keeps every move).
// The damped element's limit falls faster than its altitude (engine/core/timestep.h: the
// viscous ratio grows with the frequency), and the joints' penalties add to it, so the step
// falls by more than the floor: the beam at 1 mm steps 1.51 times as often with the floor 0.8
// (docs/results/band-mode.md), 2.85 times without it.
//
// Only the nodes where cracks are resolved move: an interior node whose mean edge length is
// more than `within` times the body's smallest keeps Gmsh's place (body key
// `mesh_jitter_within`, default 2; 0 moves every node). In the beam's coarse part (3 mm, three
// elements through the tempered ply) a randomised triangulation let the tempering stress alone
// damage a core joint at rest in one of six strength seeds, with and without the floor, where
// Gmsh's regular mesh held in 120 members (docs/results/band-mode.md).
#include <cstdint>
#include <vector>

#include "engine/setup/mesher.h"

namespace shatter {

struct DelaunayReport {
  std::size_t moved = 0, kept = 0;   // interior nodes moved, and left where a move failed the checks
  std::size_t put_back = 0;          // nodes moved and then put back by the altitude floor
  std::size_t coarse = 0;            // interior nodes left in place for their spacing (`within`)
  double min_quality = 1;            // smallest triangle quality after (engine/setup/mesh_jitter.h)
  double min_altitude = 0;           // smallest triangle altitude after (m)
};

DelaunayReport delaunay_jitter(RawMesh& mesh, uint64_t seed, uint64_t body, double floor = 0.8, double within = 2.0);

// The Delaunay triangulation of the points (counter-clockwise triangles covering their convex
// hull), for the tests and for delaunay_jitter, which keeps those inside the body.
std::vector<uint32_t> delaunay(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace shatter
