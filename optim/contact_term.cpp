#include "optim/contact_term.h"

#include <cmath>

#include "optim/soft_hinge.h"

namespace motionopt {
namespace {

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.states.num_frames);
  return in.states.num_frames;
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  const int* queried = in.points.query_index;
  const int frame_end = queried ? in.points.frame_query_end[t] : 0;
  double sum = 0.0;
  // With culling, frame t's queried points in ascending order: a body's candidates start at
  // the first of them inside it (the others are at +inf and cannot be its minimum).
  int cursor = queried ? in.points.frame_query_begin[t] : 0;
  for (int b = 0; b < B; ++b) {
    const double c = in.source.contacts[t * B + b];
    const int begin = t * P + in.layout.body_offset[b];
    const int end = t * P + in.layout.body_offset[b + 1];
    if (queried) {
      while (cursor < frame_end && queried[cursor] < begin) ++cursor;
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
      for (int k = cursor; k < frame_end && queried[k] < end && !std::isnan(best_value); ++k)
        if (queried[k] != begin) consider(queried[k]);
    } else {
      for (int i = begin + 1; i < end && !std::isnan(best_value); ++i) consider(i);
    }
    if (in.kink_smoothing > 0.0) {
      // The rounded clamp of the minimum: 0 when it is inside, as the exact one.
      const SoftHinge s = soft_hinge(in.points.phi[best], in.kink_smoothing);
      sum += s.value * c;
      if (adjoints && s.slope != 0.0)
        adjoints->point[best] += (weight * c * s.slope) * in.points.phi_grad[best];
      continue;
    }
    sum += best_value * c;
    if (adjoints && !(in.points.phi[best] < 0.0)) {
      adjoints->point[best] += (weight * c) * in.points.phi_grad[best];
    }
  }
  return sum;
}

double work(const TermInputs& in) { return 2.0 * in.layout.num_points(); }

}  // namespace

const FramedTerm kContactTerm{prepare, frame, nullptr, work};

}  // namespace motionopt
