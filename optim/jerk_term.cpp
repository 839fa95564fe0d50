#include "optim/jerk_term.h"

#include "optim/frame_coupling.h"
#include "optim/parallel_frames.h"

namespace motionopt {

double jerk_term(const TermInputs& in, double weight, TermScratch& scratch,
                 TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int K = T - 3;
  if (K <= 0) return 0.0;
  const double dt = 1.0 / in.source.fps;
  const double threshold = in.max_jerk * dt * dt * dt;
  zero_fill(scratch.frame_sum, K);
  if (adjoints) scratch.vec_coef.resize(static_cast<size_t>(K) * B);
  for_each_index(K, 40.0 * B, [&](int k) {
    double sum = 0.0;
    for (int b = 0; b < B; ++b) {
      const Vec3 j = in.states.position(k + 3, b) - 3.0 * in.states.position(k + 2, b) +
                     3.0 * in.states.position(k + 1, b) - in.states.position(k, b);
      const double n = j.norm();
      const double h = n - threshold;
      if (h > 0.0) sum += h;
      if (adjoints) {
        scratch.vec_coef[k * B + b] = (h >= 0.0 && n > 0.0) ? Vec3((weight / n) * j) : Vec3::Zero();
      }
    }
    scratch.frame_sum[k] = sum;
  });
  if (adjoints) gather_jerk_adjoints(scratch, T, B, adjoints->body);
  return sum_in_order(scratch.frame_sum, K);
}

}  // namespace motionopt
