// SLIDING = sum_{t<T-1} sum_b m_tb [rho(|e_tb|^2) + rho(g_tb^2)]   (SPEC term 7), with
//   m_tb = max(0, min(c_tb, c_{t+1,b})), rho the pseudo-Huber kernel with k = 0.03,
//   e, g as in SMOOTHNESS but zeroed where a kept body constraint covers velocity index t.
// Gradient: m e / sqrt(|e|^2 + k^2) on the velocity, m g / sqrt(g^2 + k^2) on the angle.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kSlidingTerm;

}  // namespace motionopt
