#include "optim/root_rot_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {

double root_rot_term(const TermInputs& in, double weight, TermScratch& scratch,
                     TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  zero_fill(scratch.frame_sum, T);
  for_each_index(T, 100, [&](int t) {
    const Quat& src = in.source.states.rotation(t, 0);
    const Quat& cur = in.states.rotation(t, 0);
    const double a = angle_between(src, cur);
    scratch.frame_sum[t] = a * a;
    if (adjoints) adjoints->body.rot[t * B] += (2.0 * weight * a) * angle_between_grad_b(src, cur);
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
