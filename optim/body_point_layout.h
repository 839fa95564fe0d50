// Body-local sample points of the character, flattened: per frame the points of body 0,
// then body 1, ...; world point index t * num_points() + body_offset[b] + p.
#pragma once

#include <vector>

#include "kinematics/rotation.h"

namespace motionopt {

// One list per body of body-local points (PARC's body_points; may be empty for a body).
using BodyPoints = std::vector<std::vector<Vec3>>;

struct BodyPointLayout {
  std::vector<Vec3> local;       // num_points(), body-local
  std::vector<int> body_offset;  // B + 1: points of body b are [body_offset[b], body_offset[b+1])
  std::vector<int> point_body;   // num_points(): owning body

  int num_points() const { return static_cast<int>(local.size()); }
  int num_bodies() const { return static_cast<int>(body_offset.size()) - 1; }
  int count(int b) const { return body_offset[b + 1] - body_offset[b]; }
};

// Throws std::invalid_argument when points.size() != num_bodies (both numbers named).
BodyPointLayout make_body_point_layout(const BodyPoints& points, int num_bodies);

}  // namespace motionopt
