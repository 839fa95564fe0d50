// JOINT_LIMIT (ours; weight w_joint_limits, 0 by default so PARC's totals are unchanged):
//   sum_t sum_{hinge j with a range [lo, hi]} max(0, q_tj - hi)^2 + max(0, lo - q_tj)^2
// q_tj is the hinge's dof (its angle in radians), so the gradient goes straight onto
// params.joint_dof: 2 (q - hi) above the range, -2 (lo - q) below it, 0 inside.
//
// Only single-hinge bodies are limited. A spherical body built from three MJCF hinges keeps
// its per-hinge ranges in the Model, but its dofs are PARC's exp map, not the hinge angles
// (MuJoCo composes the hinges as Euler angles, whose decomposition of a rotation is not
// unique near gimbal lock), so no range is applied there; a ball joint's cone range is not
// applied either. joint_limit_coverage() counts what is and is not limited.
#pragma once

#include <string>

#include "kinematics/model.h"
#include "kinematics/motion.h"
#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kJointLimitTerm;

struct JointLimitCoverage {
  int limited_hinges = 0;         // single-hinge bodies with a range (the limited dofs)
  int unlimited_hinges = 0;       // single-hinge bodies without one
  int spherical_with_ranges = 0;  // three-hinge or ball bodies whose ranges are not applied
};
JointLimitCoverage joint_limit_coverage(const Model& model);

struct JointLimitViolations {
  int dof_frames = 0;      // (frame, limited hinge) pairs outside the range
  double worst_rad = 0.0;  // largest distance outside a range, radians (0 when none)
  std::string worst_body;  // where the worst one is (empty when none)
  int worst_frame = -1;
};
// Over the limited hinges of `model` (those joint_limit_term reads).
JointLimitViolations joint_limit_violations(const Model& model, const MotionParams& params);

}  // namespace motionopt
