// PENETRATION = sum_t sum_b sum_p max(0, -phi(x_tbp))   (SPEC term 5, L1 depth).
// Gradient on world points: -grad phi where phi <= 0 (PyTorch's clamp passes the boundary).
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kPenetrationTerm;

}  // namespace motionopt
