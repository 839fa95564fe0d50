// Exact signed distance to a closed triangle mesh: Embree closest point (refined in
// double) signed by the angle-weighted pseudo-normal of the closest feature (Baerentzen &
// Aanaes 2005). Edges shared by more than two triangles (blocky meshes touching along an
// edge) are signed by the two triangles bounding the angular sector that holds the query.
// The sign is only meaningful for a closed, consistently oriented (CCW from outside) mesh.
// Gradient: s * (p - c) / |p - c|, exact off the surface and the medial axis; on the
// surface the feature's normal.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

class EmbreeMeshQuery;

class EmbreeSignedDistance : public SignedDistance {
 public:
  explicit EmbreeSignedDistance(const TriangleMesh& mesh);
  ~EmbreeSignedDistance() override;

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "embree"; }
  std::size_t memory_bytes() const override;

 private:
  struct Normals;
  std::unique_ptr<EmbreeMeshQuery> mesh_query_;
  std::unique_ptr<Normals> normals_;
};

}  // namespace motionopt
