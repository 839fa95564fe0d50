// Closest points on the terrain surface and vertical "drop to the ground" rays (Embree).
// One scene per terrain, built once; queries are thread-safe.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "geometry/triangle_mesh.h"

namespace motionopt {

class SurfaceProjector {
 public:
  explicit SurfaceProjector(const TriangleMesh& mesh);
  ~SurfaceProjector();
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  // Closest point of the surface to p (world); NaN when p is not finite.
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;
  // First surface hit straight down from p (world), if any.
  std::optional<Eigen::Vector3d> drop_to_ground(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionopt
