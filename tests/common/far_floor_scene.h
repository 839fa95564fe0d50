// A scene terrain whose unbounded floor plane (height floor_z, origin at x = 10) reaches far
// beyond its only other solid, a 1 m block at x = 10: the tessellated slab's box ends at
// x = 8, so motions near the origin stand on the half-space alone.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/solid.h"

namespace motionopt::testing {

inline std::vector<Solid> far_floor_scene(double floor_z, bool with_block) {
  Solid floor;
  floor.type = SolidType::kPlane;  // size 0: unbounded
  floor.pos = Eigen::Vector3d(10, 0, floor_z);
  Solid block;
  block.size = Eigen::Vector4d(0.5, 0.5, 0.5, 0);
  block.pos = Eigen::Vector3d(10, 0, 0);
  if (!with_block) return {floor};
  return {floor, block};
}

}  // namespace motionopt::testing
