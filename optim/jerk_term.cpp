#include "optim/jerk_term.h"

#include "optim/frame_coupling.h"
#include "optim/soft_hinge.h"

namespace motionopt {
namespace {

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int k) {
  const int B = in.states.num_bodies;
  const double dt = 1.0 / in.source.fps;
  const double threshold = in.max_jerk * dt * dt * dt;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const Vec3 j = in.states.position(k + 3, b) - 3.0 * in.states.position(k + 2, b) +
                   3.0 * in.states.position(k + 1, b) - in.states.position(k, b);
    const double n = j.norm();
    const double h = n - threshold;
    if (in.kink_smoothing > 0.0) {
      const SoftHinge s = soft_hinge(h, in.kink_smoothing);
      sum += s.value;
      if (adjoints)
        scratch.vec_coef[k * B + b] = n > 0.0 ? Vec3((weight * s.slope / n) * j) : Vec3::Zero();
      continue;
    }
    if (h > 0.0) sum += h;
    if (adjoints) {
      scratch.vec_coef[k * B + b] = (h >= 0.0 && n > 0.0) ? Vec3((weight / n) * j) : Vec3::Zero();
    }
  }
  return sum;
}

double work(const TermInputs& in) { return 40.0 * in.states.num_bodies; }

}  // namespace

const FramedTerm kJerkTerm{prepare_jerk_pass, frame, gather_jerk_pass, work};

}  // namespace motionopt
