#include "optim/framed_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {

double run_term(const FramedTerm& term, const TermInputs& in, double weight, TermScratch& scratch,
                TermAdjoints* adjoints) {
  const int n = term.prepare(in, scratch, adjoints != nullptr);
  if (n <= 0) return 0.0;
  for_each_index(n, term.work(in), [&](int t) {
    scratch.frame_sum[t] = term.frame(in, weight, scratch, adjoints, t);
  });
  if (adjoints && term.gather) {
    for_each_index(in.params.num_frames(), 12.0 * in.model.num_bodies(),
                   [&](int t) { term.gather(in, scratch, *adjoints, t); });
  }
  return sum_in_order(scratch.frame_sum, n);
}

}  // namespace motionopt
