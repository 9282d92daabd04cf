#pragma once
// Meshes that do not choose the crack path: a body's `mesh_seed = N` (N > 0) moves every
// interior node of its Gmsh mesh by a random vector, uniform in a disc of radius 0.3 times
// the node's shortest edge, drawn from (N, body, node). A move is kept only if every triangle
// around the node keeps its orientation and a quality q = 4 sqrt(3) A / (sum of squared
// edges) (1 for an equilateral triangle) of at least min(0.5, the lowest q among them before); else the
// node stays. Boundary nodes (on an edge of one triangle) never move, so outlines, interfaces
// between bodies meshed together, refinement and areas are kept. Deterministic per seed; the
// nodes are visited in order, so a node sees its neighbours' moves.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/setup/mesher.h"

namespace shatter {

struct JitterReport {
  std::size_t moved = 0, kept = 0;   // interior nodes moved, and left where a move failed the checks
  double min_quality_before = 1, min_quality_after = 1;
};

JitterReport jitter_mesh(RawMesh& mesh, uint64_t seed, uint64_t body);

// The edges that only one triangle has, in that triangle's order (a, b), sorted by their nodes;
// and the nodes on them.
std::vector<std::pair<uint32_t, uint32_t>> boundary_edges(const RawMesh& mesh);
std::vector<uint8_t> boundary_nodes(const RawMesh& mesh);

// q = 4 sqrt(3) A / (a^2 + b^2 + c^2), signed by orientation (negative: inverted).
double triangle_quality(double x0, double y0, double x1, double y1, double x2, double y2);

}  // namespace shatter
