// CONTACT = sum_b sum_t c_tb min_p max(0, phi(x_tbp))   (SPEC term 6).
// Gradient: c_tb grad phi at the first point attaining the minimum (torch.min's index), when
// that point's phi >= 0 (zero as soon as the chosen point touches or penetrates).
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kContactTerm;

}  // namespace motionopt
