// SurfaceProjector (geometry/surface_projection.h) on top of EmbreeMeshQuery.
#include "geometry/surface_projection.h"

#include <limits>
#include <stdexcept>

#include "geometry/embree/embree_mesh_query.h"

namespace motionopt {

struct SurfaceProjector::Impl {
  explicit Impl(const TriangleMesh& mesh) : query(mesh) {}
  EmbreeMeshQuery query;
};

SurfaceProjector::SurfaceProjector(const TriangleMesh& mesh)
    : impl_(std::make_unique<Impl>(mesh)) {}

SurfaceProjector::~SurfaceProjector() = default;

Eigen::Vector3d SurfaceProjector::closest_point(const Eigen::Vector3d& p) const {
  const ClosestPointOnMesh c = impl_->query.closest_point(p);
  // No triangle found (p not finite): the default point would be the origin, a real place.
  if (c.triangle < 0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return c.point;
}

// Only up-facing triangles count as ground, so a point inside the solid falls through the
// underside of a ledge or the floor of a closed heightfield mesh to the ground below.
std::optional<Eigen::Vector3d> SurfaceProjector::drop_to_ground(const Eigen::Vector3d& p) const {
  auto hit = impl_->query.cast_ray(p, Eigen::Vector3d(0.0, 0.0, -1.0), /*up_facing_only=*/true);
  if (!hit) return std::nullopt;
  return hit->point;
}

}  // namespace motionopt
