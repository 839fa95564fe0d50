#include "optim/jerk_simple_term.h"

#include "optim/frame_coupling.h"

namespace motionopt {
namespace {

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int k) {
  const int B = in.states.num_bodies;
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const Vec3 j = in.states.position(k + 3, b) - 3.0 * in.states.position(k + 2, b) +
                   3.0 * in.states.position(k + 1, b) - in.states.position(k, b);
    sum += j.squaredNorm();
    if (adjoints) scratch.vec_coef[k * B + b] = (2.0 * weight) * j;
  }
  return sum;
}

double work(const TermInputs& in) { return 30.0 * in.states.num_bodies; }

}  // namespace

const FramedTerm kJerkSimpleTerm{prepare_jerk_pass, frame, gather_jerk_pass, work};

}  // namespace motionopt
