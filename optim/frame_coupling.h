// Gathers per-velocity coefficients onto frames: a coefficient c on v_t = x_{t+1} - x_t adds
// +c to frame t+1 and -c to frame t. Gathering (each frame reads its two neighbours) instead
// of scattering keeps every write in one task, so results do not depend on threads.
#pragma once

#include "kinematics/forward_kinematics.h"
#include "optim/term_context.h"

namespace motionopt {

// Frame t's share of scratch.vec_coef (positions) and scratch.rot_coef (rotations), (T-1) * B
// each.
void gather_velocity_adjoints(const TermScratch& scratch, int num_frames, int num_bodies, int t,
                              BodyAdjoints& adjoints);
// Third differences j_k = p_{k+3} - 3 p_{k+2} + 3 p_{k+1} - p_k, k < T-3: frame t's share of
// the coefficients scratch.vec_coef ((T-3) * B), with weights (-1, 3, -3, 1).
void gather_jerk_adjoints(const TermScratch& scratch, int num_frames, int num_bodies, int t,
                          BodyAdjoints& adjoints);

// The passes (optim/framed_term.h) that terms of the same coupling share: the gather of a
// term over velocities, and the prepare and gather of a term over third differences (one
// position coefficient per jerk and body).
void gather_velocity_pass(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints,
                          int t);
int prepare_jerk_pass(const TermInputs& in, TermScratch& scratch, bool gradient);
void gather_jerk_pass(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints,
                      int t);

}  // namespace motionopt
