// JERK = sum_{t<T-3} sum_b max(0, |j_tb| - J dt^3)   (SPEC term 9), with the third
// difference j_tb = p_{t+3} - 3 p_{t+2} + 3 p_{t+1} - p_t, J = max_jerk, dt = 1 / fps.
// Gradient: j / |j| where |j| - J dt^3 >= 0 (and |j| > 0), spread over the four frames.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kJerkTerm;

}  // namespace motionopt
