// Meshes for display: per-vertex normals, float-friendly, in a stated frame. The character
// geoms become these in their body's frame; the terrain in world.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/triangle_mesh.h"
#include "kinematics/model.h"

namespace motionopt {

struct ShadedMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;    // unit, one per vertex
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside

  void append(const ShadedMesh& other);
  bool empty() const { return triangles.empty(); }
};

// Primitive surfaces centred at the origin; capsule and cylinder axes along z.
// `segments` is the number of subdivisions around a circle (>= 3).
ShadedMesh sphere_mesh(double radius, int segments);
ShadedMesh box_mesh(const Eigen::Vector3d& half_sizes);
// Capsule whose cylindrical part spans z in [-half_length, half_length].
ShadedMesh capsule_mesh(double radius, double half_length, int segments);
ShadedMesh cylinder_mesh(double radius, double half_length, int segments);

// Flat shading: every triangle gets its own three vertices with the face normal (for
// blocky terrain and mesh files whose normals are unknown). Degenerate triangles dropped.
ShadedMesh flat_shaded(const TriangleMesh& mesh);

// A geom's surface in its body's frame (geom pos/quat applied). Mesh geoms read
// geom.mesh_file with geometry's load_mesh, scaled by mesh_scale and flat shaded; throws
// std::runtime_error naming the geom when the file cannot be read.
ShadedMesh geom_mesh(const Geom& geom, int segments);
// All geoms of a body, merged, in the body frame (empty for bodies without geoms).
ShadedMesh body_mesh(const Body& body, int segments);

}  // namespace motionopt
