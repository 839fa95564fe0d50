#include "optim/body_constraint_term.h"

#include <algorithm>
#include <cmath>

namespace motionopt {
namespace {
double sign(double x) { return (x > 0.0) - (x < 0.0); }

// A sphere constraint's body adjoints wait in the scratch (per by_frame slot e: scalar_coef
// 1 when there is one, vec_coef on the position, rot_coef on the rotation) for the gather, so
// that they come after SMOOTHNESS's and SLIDING's, as the term order has them.
int prepare(const TermInputs& in, TermScratch& scratch, bool gradient) {
  if (in.constraints.entries.empty()) return 0;
  const int T = in.states.num_frames;
  scratch.frame_sum.resize(T);
  if (gradient) {
    const size_t slots = in.constraints.by_frame.size();
    scratch.vec_coef.resize(slots);
    scratch.rot_coef.resize(slots);
    scratch.scalar_coef.resize(slots);
  }
  return T;
}

double frame(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
             int t) {
  const int B = in.states.num_bodies;
  const int P = in.layout.num_points();
  double sum = 0.0;
  for (int e = in.constraints.frame_begin[t]; e < in.constraints.frame_begin[t + 1]; ++e) {
    const ResolvedConstraint& c = in.constraints.entries[in.constraints.by_frame[e]];
    if (adjoints) scratch.scalar_coef[e] = 0.0;
    if (c.kind == ResolvedConstraint::Kind::kSphere) {
      const int tb = t * B + c.body;
      const Vec3 arm = in.states.rot[tb] * c.offset;
      const Vec3 diff = (arm + in.states.pos[tb]) - c.point;  // centre - y
      const double d = diff.norm();
      const double s = d - c.radius;
      sum += std::abs(s);
      if (adjoints && d > 0.0) {
        const Vec3 g = (weight * sign(s) / d) * diff;
        scratch.vec_coef[e] = g;
        scratch.rot_coef[e] = arm.cross(g);
        scratch.scalar_coef[e] = 1.0;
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
  return sum;
}

void gather(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints, int t) {
  const int B = in.states.num_bodies;
  for (int e = in.constraints.frame_begin[t]; e < in.constraints.frame_begin[t + 1]; ++e) {
    if (scratch.scalar_coef[e] == 0.0) continue;
    const int tb = t * B + in.constraints.entries[in.constraints.by_frame[e]].body;
    adjoints.body.pos[tb] += scratch.vec_coef[e];
    adjoints.body.rot[tb] += scratch.rot_coef[e];
  }
}

double work(const TermInputs& in) {
  const int T = std::max(1, in.states.num_frames);
  return 20.0 * in.constraints.entries.size() / T + 100.0;
}

}  // namespace

const FramedTerm kBodyConstraintTerm{prepare, frame, gather, work};

}  // namespace motionopt
