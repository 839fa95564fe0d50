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
  // Ours, for bodies PARC's sphere/box rule does not cover (mesh, capsule, cylinder feet...):
  // the body's sole, as indices into its sample points, each held within sole_radius of its
  // world target (optim/approx_body_constraints.h). Empty: PARC's rule by the first geom.
  // PARC's files hold only `point`.
  std::vector<int> sole_points{};
  std::vector<Vec3> sole_targets{};
  double sole_radius = 0.0;
};

// One list per body of the model (empty lists for unconstrained bodies).
using BodyConstraints = std::vector<std::vector<BodyConstraint>>;

}  // namespace motionopt
