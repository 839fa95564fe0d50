// PENETRATION = sum_t sum_b sum_p max(0, -phi(x_tbp))   (SPEC term 5, L1 depth).
// Gradient on world points: -grad phi where phi <= 0 (PyTorch's clamp passes the boundary).
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double penetration_term(const TermInputs& in, double weight, TermScratch& scratch,
                        TermAdjoints* adjoints);

}  // namespace motionopt
