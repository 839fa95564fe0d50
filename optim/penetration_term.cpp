#include "optim/penetration_term.h"

#include "optim/soft_hinge.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.states.num_frames);
  return in.states.num_frames;
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  const int P = in.layout.num_points();
  const int* queried = in.points.query_index;
  double sum = 0.0;
  const double mu = in.kink_smoothing;
  auto add = [&](int i) {
    if (mu > 0.0) {  // the others, at +inf, add 0 here too
      const SoftHinge s = soft_hinge(-in.points.phi[i], mu);
      sum += s.value;
      if (adjoints && s.slope != 0.0)
        adjoints->point[i] -= (weight * s.slope) * in.points.phi_grad[i];
      return;
    }
    const double phi = in.points.phi[i];
    // Written so that a NaN phi propagates (as PyTorch's clamp does) instead of vanishing.
    if (!(phi >= 0.0)) sum -= phi;
    if (adjoints && !(phi > 0.0)) adjoints->point[i] -= weight * in.points.phi_grad[i];
  };
  if (queried) {  // the others are at +inf: they add nothing, in the same order
    for (int k = in.points.frame_query_begin[t]; k < in.points.frame_query_end[t]; ++k)
      add(queried[k]);
  } else {
    for (int i = t * P; i < (t + 1) * P; ++i) add(i);
  }
  return sum;
}

double work(const TermInputs& in) { return 4.0 * in.layout.num_points(); }

}  // namespace

const FramedTerm kPenetrationTerm{prepare, frame, nullptr, work};

}  // namespace motionopt
