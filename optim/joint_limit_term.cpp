#include "optim/joint_limit_term.h"

#include <algorithm>
#include <cmath>

namespace motionopt {
namespace {

bool limited_hinge(const Body& body) {
  return body.joint == JointType::kHinge && body.limits.lower.size() == 1 &&
         body.limits.upper.size() == 1;
}

// Signed distance outside [lo, hi]: > 0 above, < 0 below, 0 inside.
double outside(const Body& body, double q) {
  if (q > body.limits.upper[0]) return q - body.limits.upper[0];
  if (q < body.limits.lower[0]) return q - body.limits.lower[0];
  return 0.0;
}

int prepare(const TermInputs& in, TermScratch& scratch, bool) {
  scratch.frame_sum.resize(in.params.num_frames());
  return in.params.num_frames();
}

double frame(const TermInputs& in, double weight, TermScratch&, TermAdjoints* adjoints, int t) {
  double sum = 0.0;
  for (int j = 1; j < in.model.num_bodies(); ++j) {
    const Body& body = in.model.body(j);
    if (!limited_hinge(body)) continue;
    const double e = outside(body, in.params.joint_dof(t, body.dof_offset));
    sum += e * e;
    if (adjoints && e != 0.0) adjoints->params.joint_dof(t, body.dof_offset) += 2.0 * weight * e;
  }
  return sum;
}

double work(const TermInputs& in) { return 10.0 * in.model.num_bodies(); }

}  // namespace

const FramedTerm kJointLimitTerm{prepare, frame, nullptr, work};

JointLimitCoverage joint_limit_coverage(const Model& model) {
  JointLimitCoverage c;
  for (const Body& body : model.bodies()) {
    if (body.joint == JointType::kHinge) {
      (limited_hinge(body) ? c.limited_hinges : c.unlimited_hinges) += 1;
    } else if (body.joint == JointType::kSpherical && !body.limits.lower.empty()) {
      ++c.spherical_with_ranges;
    }
  }
  return c;
}

JointLimitViolations joint_limit_violations(const Model& model, const MotionParams& params) {
  validate_params(model, params, "joint_limit_violations");
  JointLimitViolations v;
  for (int t = 0; t < params.num_frames(); ++t) {
    for (int j = 1; j < model.num_bodies(); ++j) {
      const Body& body = model.body(j);
      if (!limited_hinge(body)) continue;
      const double e = std::abs(outside(body, params.joint_dof(t, body.dof_offset)));
      if (e == 0.0) continue;
      ++v.dof_frames;
      if (e > v.worst_rad) {
        v.worst_rad = e;
        v.worst_body = body.name;
        v.worst_frame = t;
      }
    }
  }
  return v;
}

}  // namespace motionopt
