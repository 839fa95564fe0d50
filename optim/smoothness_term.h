// SMOOTHNESS = sum_{t<T-1} sum_b |e_tb|^2 + g_tb^2   (SPEC term 4, not masked), with
//   e_tb = (p_{t+1,b} - p_tb) - v^_tb,  g_tb = angle(R_tb, R_{t+1,b}) - a^_tb.
// Gradient: 2 e on p_{t+1} (minus on p_t); 2 g u on R_{t+1} (minus on R_t), u the world-frame
// angle gradient.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kSmoothnessTerm;

}  // namespace motionopt
