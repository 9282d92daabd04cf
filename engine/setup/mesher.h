#pragma once
// Meshing with Gmsh's C++ API. Gmsh is not thread-safe: everything here runs before the
// parallel phase, from one thread, inside one GmshSession.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/setup/scene.h"

namespace shatter {

struct RawMesh {
  std::vector<double> x, y;        // node positions, m
  std::vector<uint32_t> tri;       // three node indices per triangle (3 n_tri)
  std::size_t triangles() const { return tri.size() / 3; }
};

// Owns gmsh::initialize / finalize. Options are set so that meshes are reproducible:
// one meshing thread, Frontal-Delaunay, and size fields alone deciding element sizes.
class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

// Mesh one body's shape (rectangle, impactor, polygon) with its refinement boxes, or read
// a physical group of a .msh file. Errors come back as SceneError at the body's position.
RawMesh mesh_body(const GmshSession& session, const BodySpec& body);

// Mesh bodies that share interfaces together (OpenCASCADE kernel, surfaces fragmented so
// that common boundaries are conforming: the nodes on them coincide exactly). Each body
// keeps its own mesh size and refinement boxes. One RawMesh per body, in the given order.
std::vector<RawMesh> mesh_group(const GmshSession& session, const std::vector<const BodySpec*>& bodies);

}  // namespace shatter
