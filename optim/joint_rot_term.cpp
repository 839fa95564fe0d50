#include "optim/joint_rot_term.h"

#include "kinematics/rotation.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.states.num_frames);
  return in.states.num_frames;
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  const int B = in.states.num_bodies;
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
  return sum;
}

double work(const TermInputs& in) { return 200.0 * in.states.num_bodies; }

}  // namespace

const FramedTerm kJointRotTerm{prepare, frame, nullptr, work};

}  // namespace motionopt
