// The union of solids given by their own signed distances: the minimum of the members'
// values (and that member's gradient). Outside every member it is the exact distance to the
// union when each member is exact outside its own solid; inside, the sign is exact and the
// depth is the deepest member's, never deeper than the union's (as backend "primitives").
// A scene's analytic solids (one PrimitivesSignedDistance) beside its meshes and hfields.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "geometry/signed_distance.h"

namespace motionopt {

class UnionSignedDistance : public SignedDistance {
 public:
  // Throws std::invalid_argument when `members` is empty or holds a null.
  UnionSignedDistance(std::vector<std::shared_ptr<const SignedDistance>> members, std::string name);
  // As above, each member with the world box holding its solid (lo, hi; infinite for an
  // unbounded one): a member is not asked about a point outside its box whose distance to the
  // box is no less than the value so far (its value cannot be lower), so the answer is the
  // same bits.
  // Throws std::invalid_argument also when the boxes are not one per member.
  UnionSignedDistance(std::vector<std::shared_ptr<const SignedDistance>> members,
                      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes,
                      std::string name);

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return name_; }
  std::size_t memory_bytes() const override;
  std::string report() const override;  // the members' reports, "; "-separated

 private:
  std::vector<std::shared_ptr<const SignedDistance>> members_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes_;  // empty: no boxes
  std::string name_;
};

}  // namespace motionopt
