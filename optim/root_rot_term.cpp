#include "optim/root_rot_term.h"

#include "kinematics/rotation.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.states.num_frames);
  return in.states.num_frames;
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  const Quat& src = in.source.states.rotation(t, 0);
  const Quat& cur = in.states.rotation(t, 0);
  const double a = angle_between(src, cur);
  if (adjoints) {
    adjoints->body.rot[t * in.states.num_bodies] +=
        (2.0 * weight * a) * angle_between_grad_b(src, cur);
  }
  return a * a;
}

double work(const TermInputs&) { return 100.0; }

}  // namespace

const FramedTerm kRootRotTerm{prepare, frame, nullptr, work};

}  // namespace motionopt
