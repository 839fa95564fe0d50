#include "geometry/embree/embree_signed_distance.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/embree/embree_mesh_query.h"

namespace motionopt {

EmbreeSignedDistance::EmbreeSignedDistance(const TriangleMesh& mesh)
    : solid_(make_solid_mesh(mesh)),
      mesh_query_(std::make_unique<EmbreeMeshQuery>(solid_.surface)) {
  const TriangleMesh& surface = solid_.surface;
  curtained_ = solid_.winding->num_curtain_edges() > 0;
  face_normals_.reserve(surface.triangles.size());
  for (const Eigen::Vector3i& t : surface.triangles) {
    const Eigen::Vector3d n = (surface.vertices[t[1]] - surface.vertices[t[0]])
                                  .cross(surface.vertices[t[2]] - surface.vertices[t[0]]);
    const double length = n.norm();
    face_normals_.push_back(length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero());
  }
}

EmbreeSignedDistance::~EmbreeSignedDistance() = default;

void EmbreeSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                                 Eigen::Vector3d* gradients) const {
  const TriangleMesh& mesh = mesh_query_->mesh();
  // Consecutive points are usually close (one character's points): the distance to the
  // previous point's closest triangle is an upper bound that lets Embree cull from the start.
  // The result does not depend on it (ties go to the lowest triangle index), so batches stay
  // deterministic.
  int previous_triangle = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite()) {  // Embree would find no triangle and report +inf
      values[i] = std::numeric_limits<double>::quiet_NaN();
      if (gradients) gradients[i].setConstant(values[i]);
      continue;
    }
    double bound = std::numeric_limits<double>::infinity();
    if (previous_triangle >= 0) {
      const Eigen::Vector3i& t = mesh.triangles[previous_triangle];
      bound = std::sqrt(closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                  mesh.vertices[t[2]])
                            .squared_distance);
    }
    ClosestPointOnMesh c = mesh_query_->closest_point(p, bound);
    if (c.triangle < 0) c = mesh_query_->closest_point(p);
    if (c.triangle < 0) {  // only when Embree dropped every triangle as degenerate
      values[i] = std::numeric_limits<double>::infinity();
      if (gradients) gradients[i].setZero();
      continue;
    }
    previous_triangle = c.triangle;
    const double distance = std::sqrt(c.squared_distance);
    // A closest point inside a face of the union surface: nothing of the surface lies
    // between p and it, so p is on the side of that face it sees (the face has solid behind
    // it and air in front). At edges and vertices, where faces may meet non-manifoldly, the
    // winding number decides. So it does behind a face of a mesh with rim curtains: a
    // curtain bounds the solid without being a face (below a sheet's tilted rim, a point
    // beyond the curtain still has its closest point inside a face above it).
    const bool face = c.feature == TriangleFeature::kFace && distance > 1e-9 &&
                      solid_.judged_faces[c.triangle] &&
                      face_normals_[c.triangle].squaredNorm() > 0.0;
    const bool behind = face && (p - c.point).dot(face_normals_[c.triangle]) < 0.0;
    const double sign = face && !(behind && curtained_)
                            ? (behind ? -1.0 : 1.0)
                            : (solid_.winding->inside(p) ? -1.0 : 1.0);
    values[i] = distance > 0.0 ? sign * distance : 0.0;
    if (gradients)
      gradients[i] = distance > 1e-12 ? Eigen::Vector3d(sign * (p - c.point) / distance)
                                      : face_normals_[c.triangle];
  }
}

std::size_t EmbreeSignedDistance::memory_bytes() const {
  return mesh_query_->memory_bytes() + face_normals_.size() * sizeof(Eigen::Vector3d) +
         solid_.winding->memory_bytes();
}

}  // namespace motionopt
