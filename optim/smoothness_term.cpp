#include "optim/smoothness_term.h"

#include "optim/frame_coupling.h"
#include "optim/parallel_frames.h"

namespace motionopt {

double smoothness_term(const TermInputs& in, double weight, TermScratch& scratch,
                       TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int V = T - 1;  // velocity indices
  if (V <= 0) return 0.0;
  zero_fill(scratch.frame_sum, V);
  if (adjoints) {
    scratch.vec_coef.resize(static_cast<size_t>(V) * B);
    scratch.rot_coef.resize(static_cast<size_t>(V) * B);
  }
  scratch.velocity_error.resize(static_cast<size_t>(V) * B);
  scratch.rotation_velocity_error.resize(static_cast<size_t>(V) * B);
  scratch.rotation_velocity_axis.resize(static_cast<size_t>(V) * B);
  for_each_index(V, 150.0 * B, [&](int t) {
    double sum = 0.0;
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      const Vec3 e =
          (in.states.position(t + 1, b) - in.states.position(t, b)) - in.source.body_vel[i];
      const Quat& r0 = in.states.rotation(t, b);
      const Quat& r1 = in.states.rotation(t + 1, b);
      Vec3 axis;
      const double g = angle_between_and_grad_b(r0, r1, &axis) - in.source.body_rot_vel[i];
      scratch.velocity_error[i] = e;
      scratch.rotation_velocity_error[i] = g;
      scratch.rotation_velocity_axis[i] = axis;
      sum += e.squaredNorm() + g * g;
      if (adjoints) {
        scratch.vec_coef[i] = (2.0 * weight) * e;
        scratch.rot_coef[i] = (2.0 * weight * g) * axis;
      }
    }
    scratch.frame_sum[t] = sum;
  });
  scratch.velocity_errors_evaluation = scratch.evaluation;
  if (adjoints) gather_velocity_adjoints(scratch, T, B, adjoints->body);
  return sum_in_order(scratch.frame_sum, V);
}

}  // namespace motionopt
