// Topology checks for triangle meshes: what the SDF backends need to know before they trust
// a mesh (a sign from pseudonormals or flood fill needs it closed and consistently oriented).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt {

struct MeshReport {
  std::size_t num_vertices = 0, num_triangles = 0, num_edges = 0;
  std::size_t invalid_indices = 0;       // triangles referring to a missing vertex
  std::size_t non_finite_vertices = 0;   // NaN or infinite coordinates
  std::size_t degenerate_triangles = 0;  // repeated index or zero (finite) area
  std::size_t boundary_edges = 0;        // used by exactly one triangle (open surface)
  std::size_t non_manifold_edges = 0;    // used by three or more triangles
  std::size_t inconsistent_edges = 0;    // two triangles traverse it in the same direction
  std::size_t unreferenced_vertices = 0;
  double signed_volume = 0.0;  // > 0 when closed and oriented outward

  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  bool consistently_oriented() const { return inconsistent_edges == 0; }
  // Closed, edge-manifold, consistently and outward oriented, valid indices and coordinates.
  bool watertight() const {
    return closed() && consistently_oriented() && invalid_indices == 0 &&
           non_finite_vertices == 0 && signed_volume > 0.0;
  }
  std::string summary() const;  // one line, for logs and error messages
};

MeshReport check_mesh(const TriangleMesh& mesh);
// check_mesh with faces meeting wherever their corners coincide (a file may list a vertex once
// per face).
MeshReport check_mesh_by_position(const TriangleMesh& mesh);
// Per vertex, the first vertex at a bitwise-equal position (-0 as +0).
std::vector<int> weld_by_position(const TriangleMesh& mesh);
// Per triangle, its component: triangles sharing a vertex of `welded` (weld_by_position) are
// in one. Components are numbered 0, 1, ... in the order of their first triangle. Triangles
// must index valid vertices.
std::vector<int> triangle_components(const TriangleMesh& mesh, const std::vector<int>& welded);
// Volume by the divergence theorem (assumes a closed mesh; invalid triangles are skipped).
double mesh_signed_volume(const TriangleMesh& mesh);

}  // namespace motionopt
