#include "optim/root_pos_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {

double root_pos_term(const TermInputs& in, double weight, TermScratch& scratch,
                     TermAdjoints* adjoints) {
  const int T = in.params.num_frames();
  zero_fill(scratch.frame_sum, T);
  for_each_index(T, 10, [&](int t) {
    const Vec3 d =
        in.params.root_pos.row(t).transpose() - in.source.params.root_pos.row(t).transpose();
    scratch.frame_sum[t] = d.squaredNorm();
    if (adjoints) adjoints->params.root_pos.row(t) += (2.0 * weight) * d.transpose();
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
