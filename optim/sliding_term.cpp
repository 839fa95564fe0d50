#include "optim/sliding_term.h"

#include <algorithm>

#include "optim/frame_coupling.h"
#include "optim/parallel_frames.h"
#include "optim/pseudo_huber.h"

namespace motionopt {

double sliding_term(const TermInputs& in, double weight, TermScratch& scratch,
                    TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int V = T - 1;
  if (V <= 0) return 0.0;
  constexpr double k = kSlidingHuberScale;
  const std::vector<double>& c = in.source.contacts;
  const std::vector<unsigned char>& mask = in.constraints.sliding_mask;
  zero_fill(scratch.frame_sum, V);
  if (adjoints) {
    scratch.vec_coef.assign(static_cast<size_t>(V) * B, Vec3::Zero());
    scratch.rot_coef.assign(static_cast<size_t>(V) * B, Vec3::Zero());
  }
  // SMOOTHNESS (earlier in the same evaluation) has the same velocity errors, bit for bit.
  const bool shared = scratch.evaluation > 0 &&
                      scratch.velocity_errors_evaluation == scratch.evaluation &&
                      scratch.velocity_error.size() == static_cast<size_t>(V) * B;
  for_each_index(V, 150.0 * B, [&](int t) {
    double sum = 0.0;
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      const double m = std::max(0.0, std::min(c[i], c[i + B]));
      // Adds m * (...) = 0 to the sum and nothing to the adjoints (finite states; a NaN
      // state is reported by SMOOTHNESS, which reads every body).
      if (m == 0.0) continue;
      Vec3 e = Vec3::Zero();
      double g = 0.0;
      Vec3 u = Vec3::Zero();
      if (!mask[i] && shared) {
        e = scratch.velocity_error[i];
        g = scratch.rotation_velocity_error[i];
        u = scratch.rotation_velocity_axis[i];
      } else if (!mask[i]) {
        e = (in.states.position(t + 1, b) - in.states.position(t, b)) - in.source.body_vel[i];
        const Quat& r0 = in.states.rotation(t, b);
        const Quat& r1 = in.states.rotation(t + 1, b);
        g = angle_between_and_grad_b(r0, r1, &u) - in.source.body_rot_vel[i];
      }
      const PseudoHuber he = pseudo_huber(e.squaredNorm(), k);
      const PseudoHuber hg = pseudo_huber(g * g, k);
      sum += m * (he.value + hg.value);
      if (adjoints) {
        scratch.vec_coef[i] = (2.0 * weight * m * he.d_squared) * e;
        scratch.rot_coef[i] = (2.0 * weight * m * hg.d_squared * g) * u;
      }
    }
    scratch.frame_sum[t] = sum;
  });
  if (adjoints) gather_velocity_adjoints(scratch, T, B, adjoints->body);
  return sum_in_order(scratch.frame_sum, V);
}

}  // namespace motionopt
