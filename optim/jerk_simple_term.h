// JERK_SIMPLE = sum_{t<T-3} sum_b |j_tb|^2   (simplified optimization; j as in JERK).
// Gradient: 2 j spread over the four frames.
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double jerk_simple_term(const TermInputs& in, double weight, TermScratch& scratch,
                        TermAdjoints* adjoints);

}  // namespace motionopt
