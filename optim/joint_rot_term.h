// JOINT_ROT = sum_t sum_{j>=1} angle(J^_tj, J_tj)^2   (SPEC term 3; J: local joint rotation).
// Gradient on the joint rotations themselves (BodyAdjoints::joint_rot): the reverse pass of
// forward kinematics turns it into dof gradients with the exp-map VJP it computes anyway.
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double joint_rot_term(const TermInputs& in, double weight, TermScratch& scratch,
                      TermAdjoints* adjoints);

}  // namespace motionopt
