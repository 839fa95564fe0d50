// "mesh-exact": the accuracy reference on meshes. CGAL AABB-tree closest point (with the
// KD-tree accelerator) on the boundary of the solid the mesh stands for, signed by the
// generalized winding number (geometry/solid_mesh.h): overlapping components, touching
// faces, self-intersections, duplicated faces, holes and open terrain sheets are signed
// as a person would expect, and depths inside overlaps are distances to the union's
// boundary (faces inside another component are not surface). Nothing is refused for
// being open; report() says what was found.
// Slow (tens of microseconds per query); meant for reference values and tests.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/solid_mesh.h"
#include "geometry/triangle_mesh.h"

namespace motionopt {

class CgalSignedDistance : public SignedDistance {
 public:
  // Throws std::invalid_argument naming the mesh for an empty mesh, an invalid index or a
  // non-finite vertex (make_solid_mesh).
  explicit CgalSignedDistance(const TriangleMesh& mesh);
  ~CgalSignedDistance() override;

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "mesh-exact"; }
  std::size_t memory_bytes() const override;
  std::string report() const override;
  // Where the mesh bounds a closed solid (see EmbreeSignedDistance::exact).
  bool exact() const override;
  const SolidMesh& solid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionopt
