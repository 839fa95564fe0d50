#include "optim/penetration_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {

double penetration_term(const TermInputs& in, double weight, TermScratch& scratch,
                        TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int P = in.layout.num_points();
  zero_fill(scratch.frame_sum, T);
  const int* queried = in.points.query_index;
  const int* frame_begin = in.points.frame_query_begin;
  const int* frame_end = in.points.frame_query_end;
  for_each_index(T, 4.0 * P, [&](int t) {
    double sum = 0.0;
    auto add = [&](int i) {
      const double phi = in.points.phi[i];
      // Written so that a NaN phi propagates (as PyTorch's clamp does) instead of vanishing.
      if (!(phi >= 0.0)) sum -= phi;
      if (adjoints && !(phi > 0.0)) adjoints->point[i] -= weight * in.points.phi_grad[i];
    };
    if (queried) {  // the others are at +inf: they add nothing, in the same order
      for (int k = frame_begin[t]; k < frame_end[t]; ++k) add(queried[k]);
    } else {
      for (int i = t * P; i < (t + 1) * P; ++i) add(i);
    }
    scratch.frame_sum[t] = sum;
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
