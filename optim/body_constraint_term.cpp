#include "optim/body_constraint_term.h"

#include <cmath>

#include "optim/parallel_frames.h"

namespace motionopt {
namespace {
double sign(double x) { return (x > 0.0) - (x < 0.0); }
}  // namespace

double body_constraint_term(const TermInputs& in, double weight, TermScratch& scratch,
                            TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  const std::vector<ResolvedConstraint>& entries = in.constraints.entries;
  zero_fill(scratch.frame_sum, T);
  if (entries.empty()) return 0.0;
  for_each_index(T, 20.0 * entries.size() / T + 100.0, [&](int t) {
    double sum = 0.0;
    for (int e = in.constraints.frame_begin[t]; e < in.constraints.frame_begin[t + 1]; ++e) {
      const ResolvedConstraint& c = entries[in.constraints.by_frame[e]];
      const int tb = t * B + c.body;
      if (c.kind == ResolvedConstraint::Kind::kSphere) {
        const Vec3 arm = in.states.rot[tb] * c.offset;
        const Vec3 diff = (arm + in.states.pos[tb]) - c.point;  // centre - y
        const double d = diff.norm();
        const double s = d - c.radius;
        sum += std::abs(s);
        if (adjoints && d > 0.0) {
          const Vec3 g = (weight * sign(s) / d) * diff;
          adjoints->body.pos[tb] += g;
          adjoints->body.rot[tb] += arm.cross(g);
        }
      } else if (c.kind == ResolvedConstraint::Kind::kSole) {
        for (size_t k = 0; k < c.sole_layout_points.size(); ++k) {
          const int i = t * P + c.sole_layout_points[k];
          const Vec3 diff = in.points.pos[i] - c.sole_targets[k];
          const double d = diff.norm();
          const double s = d - c.radius;
          if (s > 0.0) sum += s;
          if (adjoints && s >= 0.0 && d > 0.0) adjoints->point[i] += (weight / d) * diff;
        }
      } else {
        const int first = t * P + in.layout.body_offset[c.body];
        for (int i = first; i < first + c.num_sole_points; ++i) {
          const Vec3 diff = in.points.pos[i] - c.point;
          const double d = diff.norm();
          const double s = d - c.radius;
          if (s > 0.0) sum += s;
          if (adjoints && s >= 0.0 && d > 0.0) adjoints->point[i] += (weight / d) * diff;
        }
      }
    }
    scratch.frame_sum[t] = sum;
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
