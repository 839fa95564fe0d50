// Backend "primitives": the exact signed distance of a union of analytic solids (a scene
// made only of planes, boxes, spheres, capsules, cylinders and ellipsoids), as the minimum
// of the solids' own signed distances.
// - Outside every solid: the exact distance to the union.
// - Inside: the sign is exact; the value is the depth in the solid that holds the point
//   deepest, so it is exact where one solid holds the point and never deeper than the true
//   depth of the union elsewhere (faces of one solid inside another are not surface, the
//   union's surface is at least as far as any one solid's).
// - The gradient is that solid's exact gradient.
// Each point tests the solids whose bounding sphere could beat the best distance so far;
// the answer is the same as testing all of them.
#pragma once

#include <string>
#include <vector>

#include "geometry/signed_distance.h"
#include "geometry/solid.h"

namespace motionopt {

class PrimitivesSignedDistance : public SignedDistance {
 public:
  // Throws std::invalid_argument naming `source` and the solid when a solid is a mesh or an
  // hfield, or when there are no solids.
  PrimitivesSignedDistance(std::vector<Solid> solids, const std::string& source);

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "primitives"; }
  // A minimum of the solids' exact SDFs is 1-Lipschitz.
  bool exact() const override { return true; }
  std::size_t memory_bytes() const override;

 private:
  double query_one(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;
  double lower_bound(std::size_t solid, const Eigen::Vector3d& p) const;

  std::vector<Solid> solids_;
  std::vector<Eigen::Vector3d> centres_;
  std::vector<double> radii_;  // infinite: an unbounded plane, evaluated exactly
};

}  // namespace motionopt
