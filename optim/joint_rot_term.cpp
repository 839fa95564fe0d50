#include "optim/joint_rot_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {

double joint_rot_term(const TermInputs& in, double weight, TermScratch& scratch,
                      TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  zero_fill(scratch.frame_sum, T);
  for_each_index(T, 200.0 * B, [&](int t) {
    double sum = 0.0;
    for (int j = 1; j < B; ++j) {
      const Body& body = in.model.body(j);
      if (body.num_dofs == 0) continue;  // fixed: identity on both sides
      const Quat& src = in.source.states.joint_rot[t * B + j];
      const Quat& cur = in.states.joint_rot[t * B + j];
      Vec3 axis;
      const double a = angle_between_and_grad_b(src, cur, &axis);
      sum += a * a;
      if (!adjoints || a == 0.0) continue;
      // `axis` is the angle's gradient for J' = exp(eps) J; the reverse pass of forward
      // kinematics takes it in the joint's frame (J' = J exp(eps)).
      adjoints->body.joint_rot[t * B + j] += cur.conjugate() * ((2.0 * weight * a) * axis);
    }
    scratch.frame_sum[t] = sum;
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
