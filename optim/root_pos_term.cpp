#include "optim/root_pos_term.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.params.num_frames());
  return in.params.num_frames();
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  const Vec3 d =
      in.params.root_pos.row(t).transpose() - in.source.params.root_pos.row(t).transpose();
  if (adjoints) adjoints->params.root_pos.row(t) += (2.0 * weight) * d.transpose();
  return d.squaredNorm();
}

double work(const TermInputs&) { return 10.0; }

}  // namespace

const FramedTerm kRootPosTerm{prepare, frame, nullptr, work};

}  // namespace motionopt
