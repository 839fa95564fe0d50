// ROOT_POS = sum_t |r_t - r^_t|^2   (SPEC term 1; r: root position, world).
// Gradient: 2 (r_t - r^_t), added directly on params.root_pos.
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double root_pos_term(const TermInputs& in, double weight, TermScratch& scratch,
                     TermAdjoints* adjoints);

}  // namespace motionopt
