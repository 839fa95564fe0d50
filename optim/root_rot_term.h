// ROOT_ROT = sum_t angle(Q^_t, Q_t)^2   (SPEC term 2; Q_t = quat(omega_t) = R_t0).
// Gradient: 2 angle * angle_between_grad_b, a world-frame rotation adjoint on body 0 (the FK
// VJP carries it through the exp map).
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kRootRotTerm;

}  // namespace motionopt
