// A body constraint: body b should stay at `point` (world) over frames start..end
// (inclusive), as PARC's misc_data["opt:body_constraints"] stores them.
#pragma once

#include <vector>

#include "kinematics/rotation.h"

namespace motionopt {

struct BodyConstraint {
  int start_frame = 0;
  int end_frame = 0;  // inclusive
  Vec3 point = Vec3::Zero();
};

// One list per body of the model (empty lists for unconstrained bodies).
using BodyConstraints = std::vector<std::vector<BodyConstraint>>;

}  // namespace motionopt
