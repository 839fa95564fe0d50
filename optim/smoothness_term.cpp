#include "optim/smoothness_term.h"

#include "kinematics/rotation.h"
#include "optim/frame_coupling.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool gradient) {
  const int V = in.states.num_frames - 1;  // velocity indices
  if (V <= 0) return 0;
  const size_t n = static_cast<size_t>(V) * in.states.num_bodies;
  scratch.frame_sum.resize(V);
  if (gradient) {
    scratch.vec_coef.resize(n);
    scratch.rot_coef.resize(n);
  }
  if (VelocityErrors* shared = scratch.velocity) {
    shared->position.resize(n);
    shared->angle.resize(n);
    shared->angle_axis.resize(n);
  }
  return V;
}

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int t) {
  const int B = in.states.num_bodies;
  VelocityErrors* shared = scratch.velocity;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const int i = t * B + b;
    const Vec3 e =
        (in.states.position(t + 1, b) - in.states.position(t, b)) - in.source.body_vel[i];
    const Quat& r0 = in.states.rotation(t, b);
    const Quat& r1 = in.states.rotation(t + 1, b);
    Vec3 axis;
    const double g = angle_between_and_grad_b(r0, r1, &axis) - in.source.body_rot_vel[i];
    if (shared) {
      shared->position[i] = e;
      shared->angle[i] = g;
      shared->angle_axis[i] = axis;
    }
    sum += e.squaredNorm() + g * g;
    if (adjoints) {
      scratch.vec_coef[i] = (2.0 * weight) * e;
      scratch.rot_coef[i] = (2.0 * weight * g) * axis;
    }
  }
  return sum;
}

double work(const TermInputs& in) { return 150.0 * in.states.num_bodies; }

}  // namespace

const FramedTerm kSmoothnessTerm{prepare, frame, gather_velocity_pass, work};

}  // namespace motionopt
