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
  const int* queried = in.points.query_index;
  const int* frame_begin = in.points.frame_query_begin;
  const int* frame_end = in.points.frame_query_end;
  for_each_index(T, 2.0 * P, [&](int t) {
    double sum = 0.0;
    // With culling, frame t's queried points in ascending order: a body's candidates start
    // at the first of them inside it (the others are at +inf and cannot be its minimum).
    int cursor = queried ? frame_begin[t] : 0;
    for (int b = 0; b < B; ++b) {
      const double c = in.source.contacts[t * B + b];
      const int begin = t * P + in.layout.body_offset[b];
      const int end = t * P + in.layout.body_offset[b + 1];
      if (queried) {
        while (cursor < frame_end[t] && queried[cursor] < begin) ++cursor;
      }
      if (c == 0.0 || begin == end) continue;
      // First index of the minimum of max(0, phi), as torch.min reports it.
      // A NaN phi wins (torch.min propagates NaN), so it cannot vanish.
      auto clamped = [](double phi) { return phi < 0.0 ? 0.0 : phi; };
      int best = begin;
      double best_value = clamped(in.points.phi[begin]);
      auto consider = [&](int i) {
        const double v = clamped(in.points.phi[i]);
        if (v < best_value || std::isnan(v)) {
          best_value = v;
          best = i;
        }
      };
      if (queried) {
        for (int k = cursor; k < frame_end[t] && queried[k] < end && !std::isnan(best_value); ++k)
          if (queried[k] != begin) consider(queried[k]);
      } else {
        for (int i = begin + 1; i < end && !std::isnan(best_value); ++i) consider(i);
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
