#include "optim/jerk_simple_term.h"

#include "optim/frame_coupling.h"
#include "optim/parallel_frames.h"

namespace motionopt {

double jerk_simple_term(const TermInputs& in, double weight, TermScratch& scratch,
                        TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int K = T - 3;
  if (K <= 0) return 0.0;
  zero_fill(scratch.frame_sum, K);
  if (adjoints) scratch.vec_coef.resize(static_cast<size_t>(K) * B);
  for_each_index(K, 30.0 * B, [&](int k) {
    double sum = 0.0;
    for (int b = 0; b < B; ++b) {
      const Vec3 j = in.states.position(k + 3, b) - 3.0 * in.states.position(k + 2, b) +
                     3.0 * in.states.position(k + 1, b) - in.states.position(k, b);
      sum += j.squaredNorm();
      if (adjoints) scratch.vec_coef[k * B + b] = (2.0 * weight) * j;
    }
    scratch.frame_sum[k] = sum;
  });
  if (adjoints) gather_jerk_adjoints(scratch, T, B, adjoints->body);
  return sum_in_order(scratch.frame_sum, K);
}

}  // namespace motionopt
