// JOINT_ROT = sum_t sum_{j>=1} angle(J^_tj, J_tj)^2   (SPEC term 3; J: local joint rotation).
// Gradient directly on the dofs: with u = d angle / d(left perturbation of J),
// hinge: u . axis; spherical (exp map w): u . 2 vec((dq/dw_k) conj(q)) per component.
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double joint_rot_term(const TermInputs& in, double weight, TermScratch& scratch,
                      TermAdjoints* adjoints);

}  // namespace motionopt
