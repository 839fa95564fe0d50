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
  open_ = !solid_.report.closed_solid();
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
  query_with_hints(points, count, values, gradients, nullptr);
}

void EmbreeSignedDistance::query_with_hints(const Eigen::Vector3d* points, std::size_t count,
                                            double* values, Eigen::Vector3d* gradients,
                                            int* hints) const {
  // Without a valid hint, the previous point's closest triangle bounds the search:
  // consecutive points are usually close (one character's points).
  const int triangles = static_cast<int>(mesh_query_->mesh().triangles.size());
  int previous_triangle = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const bool hinted = hints && hints[i] >= 0 && hints[i] < triangles;
    const int found = query_one(points[i], hinted ? hints[i] : previous_triangle, values[i],
                                gradients ? &gradients[i] : nullptr);
    if (found >= 0) previous_triangle = found;
    if (hints) hints[i] = found;
  }
}

bool EmbreeSignedDistance::unsigned_distances(const Eigen::Vector3d* points, std::size_t count,
                                              double cap, double* distances) const {
  if (!exact()) return false;  // an open mesh's sign also changes away from its faces
  mesh_query_->distances_near(points, count, cap, distances);
  return true;
}

// The result does not depend on `bound_triangle` (any triangle's distance bounds the search;
// ties go to the lowest triangle index), so batches and hints change no bit.
int EmbreeSignedDistance::query_one(const Eigen::Vector3d& p, int bound_triangle, double& value,
                                    Eigen::Vector3d* gradient) const {
  const TriangleMesh& mesh = mesh_query_->mesh();
  if (!p.allFinite()) {  // Embree would find no triangle and report +inf
    value = std::numeric_limits<double>::quiet_NaN();
    if (gradient) gradient->setConstant(value);
    return -1;
  }
  double bound = std::numeric_limits<double>::infinity();
  if (bound_triangle >= 0) {
    const Eigen::Vector3i& t = mesh.triangles[bound_triangle];
    bound = std::sqrt(
        closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]])
            .squared_distance);
  }
  ClosestPointOnMesh c = mesh_query_->closest_point(p, bound);
  if (c.triangle < 0) c = mesh_query_->closest_point(p);
  if (c.triangle < 0) {  // only when Embree dropped every triangle as degenerate
    value = std::numeric_limits<double>::infinity();
    if (gradient) gradient->setZero();
    return -1;
  }
  const double distance = std::sqrt(c.squared_distance);
  // A closest point inside a face of the union surface: nothing of the surface lies
  // between p and it, so p is on the side of that face it sees (the face has solid behind
  // it and air in front). At edges and vertices, where faces may meet non-manifoldly, the
  // winding number decides. So it does behind a face of an open mesh: a rim's curtain
  // bounds the solid without being a face (below a sheet's tilted rim, a point beyond the
  // curtain still has its closest point inside a face above it), and so does a hole's span.
  const bool face = c.feature == TriangleFeature::kFace && distance > 1e-9 &&
                    solid_.judged_faces[c.triangle] &&
                    face_normals_[c.triangle].squaredNorm() > 0.0;
  const bool behind = face && (p - c.point).dot(face_normals_[c.triangle]) < 0.0;
  const double sign = face && !(behind && open_) ? (behind ? -1.0 : 1.0)
                                                  : (solid_.winding->inside(p) ? -1.0 : 1.0);
  value = distance > 0.0 ? sign * distance : 0.0;
  if (gradient)
    *gradient = distance > 1e-12 ? Eigen::Vector3d(sign * (p - c.point) / distance)
                                 : face_normals_[c.triangle];
  return c.triangle;
}

std::size_t EmbreeSignedDistance::memory_bytes() const {
  return mesh_query_->memory_bytes() + face_normals_.size() * sizeof(Eigen::Vector3d) +
         solid_.winding->memory_bytes();
}

}  // namespace motionopt
