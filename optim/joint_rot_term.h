// JOINT_ROT = sum_t sum_{j>=1} angle(J^_tj, J_tj)^2   (SPEC term 3; J: local joint rotation).
// Gradient on the joint rotations themselves (BodyAdjoints::joint_rot): the reverse pass of
// forward kinematics turns it into dof gradients with the exp-map VJP it computes anyway.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kJointRotTerm;

}  // namespace motionopt
