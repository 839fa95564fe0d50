// "mesh-exact": the accuracy reference on meshes. CGAL AABB-tree closest point (with the
// KD-tree accelerator) signed by Side_of_triangle_mesh (ray parity, robust predicates).
// The mesh must be closed: an open or non-manifold mesh is rejected with
// std::invalid_argument (identical vertices are welded once before giving up).
// Slow (tens of microseconds per query); meant for reference values and tests.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

class CgalSignedDistance : public SignedDistance {
 public:
  explicit CgalSignedDistance(const TriangleMesh& mesh);
  ~CgalSignedDistance() override;

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "mesh-exact"; }
  std::size_t memory_bytes() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionopt
