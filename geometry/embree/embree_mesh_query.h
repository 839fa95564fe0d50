// Closest points and ray hits on a triangle mesh through Embree. Embree is float32, so
// the mesh is shifted to a local origin (its bounding-box centre) and every reported point
// is refined in double from the reported triangle. Built once; queries are thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace motionopt {

// Which part of a triangle holds a closest point; index is the vertex (0..2) or the edge
// (0: v0v1, 1: v1v2, 2: v2v0) within the triangle.
enum class TriangleFeature { kFace, kEdge, kVertex };

struct ClosestPointOnMesh {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world
  double squared_distance = std::numeric_limits<double>::infinity();
  int triangle = -1;  // -1: nothing within the search radius
  TriangleFeature feature = TriangleFeature::kFace;
  int feature_index = 0;
};

struct RayHitOnMesh {
  Eigen::Vector3d point;  // world
  double distance;        // along the (unit) ray direction
  int triangle;
};

// Closest point of triangle (a, b, c) to p in double, with the feature that holds it
// (Ericson, Real-Time Collision Detection, 5.1.5). Degenerate triangles fall back to
// their edges.
ClosestPointOnMesh closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b, const Eigen::Vector3d& c);

class EmbreeMeshQuery {
 public:
  // Throws std::invalid_argument when the mesh is empty or indexes a missing vertex.
  explicit EmbreeMeshQuery(const TriangleMesh& mesh);
  ~EmbreeMeshQuery();
  EmbreeMeshQuery(const EmbreeMeshQuery&) = delete;
  EmbreeMeshQuery& operator=(const EmbreeMeshQuery&) = delete;

  // Exact (double) closest point within max_distance of p; ties between triangles at the
  // same distance go to the lower triangle index, so the result is deterministic.
  ClosestPointOnMesh closest_point(
      const Eigen::Vector3d& p,
      double max_distance = std::numeric_limits<double>::infinity()) const;
  // min(distance to the mesh, cap) for each of `count` points lying close together (one leaf
  // of a grid), as closest_point measures it: the triangles that can be
  // closest to some point under cap are gathered once (one Embree query), then each point is
  // measured against them. Cheaper than a closest_point per point where few triangles lie
  // near; where many do, it takes closest_point per point.
  void distances_near(const Eigen::Vector3d* points, std::size_t count, double cap,
                      double* distances) const;
  // First hit along origin + t * direction (direction need not be unit), t > 0. When
  // up_facing_only, hits on triangles whose normal does not point up (n.z <= 0) are
  // passed through.
  std::optional<RayHitOnMesh> cast_ray(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction,
                                       bool up_facing_only = false) const;

  const TriangleMesh& mesh() const;
  // Embree's BVH (as counted by its memory monitor) plus our copies of the mesh.
  std::size_t memory_bytes() const;

 private:
  // distances_near for points[group], whose box is lo..hi.
  void distances_of_group(const Eigen::Vector3d* points, const std::vector<std::size_t>& group,
                          const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cap,
                          double* distances) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionopt
