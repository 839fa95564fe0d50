#include "optim/contact_term.h"

#include <algorithm>
#include <cmath>

#include "optim/parallel_frames.h"

namespace motionopt {

double contact_term(const TermInputs& in, double weight, TermScratch& scratch,
                    TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  zero_fill(scratch.frame_sum, T);
  for_each_index(T, 2.0 * P, [&](int t) {
    double sum = 0.0;
    for (int b = 0; b < B; ++b) {
      const double c = in.source.contacts[t * B + b];
      const int begin = t * P + in.layout.body_offset[b];
      const int end = t * P + in.layout.body_offset[b + 1];
      if (c == 0.0 || begin == end) continue;
      // First index of the minimum of max(0, phi), as torch.min reports it.
      // A NaN phi wins (torch.min propagates NaN), so it cannot vanish.
      auto clamped = [](double phi) { return phi < 0.0 ? 0.0 : phi; };
      int best = begin;
      double best_value = clamped(in.points.phi[begin]);
      for (int i = begin + 1; i < end && !std::isnan(best_value); ++i) {
        const double v = clamped(in.points.phi[i]);
        if (v < best_value || std::isnan(v)) {
          best_value = v;
          best = i;
        }
      }
      sum += best_value * c;
      if (adjoints && !(in.points.phi[best] < 0.0)) {
        adjoints->point[best] += (weight * c) * in.points.phi_grad[best];
      }
    }
    scratch.frame_sum[t] = sum;
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
