// JERK_SIMPLE = sum_{t<T-3} sum_b |j_tb|^2   (simplified optimization; j as in JERK).
// Gradient: 2 j spread over the four frames.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kJerkSimpleTerm;

}  // namespace motionopt
