// BODY_CONSTRAINT (SPEC term 8), per kept constraint (body b, frames s..e, point y):
//   sphere: sum_t | |y - (R_tb o + p_tb)| - rho |
//   box:    sum_t sum_{p < 18} max(0, |y - x_tbp| - rho),  rho = 1.25 |half sizes|
//   sole (ours, any other body): sum_t sum_{p in sole} max(0, |y_p - x_tbp| - sole_radius),
//           each sole point p with its own target y_p (approx_body_constraints.h)
// Subgradients as PyTorch: sign(0) = 0, d|v|/dv at v = 0 is 0, clamp passes at 0.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kBodyConstraintTerm;

}  // namespace motionopt
