// ROOT_POS = sum_t |r_t - r^_t|^2   (SPEC term 1; r: root position, world).
// Gradient: 2 (r_t - r^_t), added directly on params.root_pos.
#pragma once

#include "optim/framed_term.h"

namespace motionopt {

extern const FramedTerm kRootPosTerm;

}  // namespace motionopt
