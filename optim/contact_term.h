// CONTACT = sum_b sum_t c_tb min_p max(0, phi(x_tbp))   (SPEC term 6).
// Gradient: c_tb grad phi at the first point attaining the minimum (torch.min's index), when
// that point's phi >= 0 (zero as soon as the chosen point touches or penetrates).
#pragma once

#include "optim/term_context.h"

namespace motionopt {

// Returns the unweighted value; adds weight * gradient to `adjoints` when not null.
double contact_term(const TermInputs& in, double weight, TermScratch& scratch,
                    TermAdjoints* adjoints);

}  // namespace motionopt
