// A mesh's content (vertex and triangle counts, then their bytes) in a cache key.
#pragma once

#include "geometry/fnv1a_hash.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

inline void hash_mesh(Fnv1a& f, const TriangleMesh& mesh) {
  f.value(mesh.vertices.size());
  f.value(mesh.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices) f.bytes(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) f.bytes(t.data(), 3 * sizeof(int));
}

}  // namespace motionopt
