#include "optim/joint_rot_term.h"

#include "optim/parallel_frames.h"

namespace motionopt {
namespace {

// d angle / d w for a spherical joint q = quat(w): u . 2 vec((dq/dw_k) conj(q)).
Vec3 exp_map_angle_gradient(const Vec3& w, const Quat& q, const Vec3& u) {
  const Eigen::Matrix<double, 4, 3> dq = quat_from_exp_map_jacobian(w);
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    const Quat dqk(dq(3, k), dq(0, k), dq(1, k), dq(2, k));  // Eigen's ctor is (w, x, y, z)
    g[k] = 2.0 * u.dot((dqk * q.conjugate()).vec());
  }
  return g;
}

}  // namespace

double joint_rot_term(const TermInputs& in, double weight, TermScratch& scratch,
                      TermAdjoints* adjoints) {
  const int T = in.states.num_frames;
  const int B = in.states.num_bodies;
  zero_fill(scratch.frame_sum, T);
  for_each_index(T, 200.0 * B, [&](int t) {
    double sum = 0.0;
    for (int j = 1; j < B; ++j) {
      const Body& body = in.model.body(j);
      if (body.num_dofs == 0) continue;  // fixed: identity on both sides
      const Quat& src = in.source.states.joint_rot[t * B + j];
      const Quat& cur = in.states.joint_rot[t * B + j];
      Vec3 axis;
      const double a = angle_between_and_grad_b(src, cur, &axis);
      sum += a * a;
      if (!adjoints || a == 0.0) continue;
      const Vec3 u = (2.0 * weight * a) * axis;
      double* g = &adjoints->params.joint_dof(t, body.dof_offset);
      if (body.joint == JointType::kHinge) {
        g[0] += u.dot(body.hinge_axis);
      } else if (body.joint == JointType::kSpherical) {
        const Vec3 w(in.params.joint_dof(t, body.dof_offset),
                     in.params.joint_dof(t, body.dof_offset + 1),
                     in.params.joint_dof(t, body.dof_offset + 2));
        const Vec3 gw = exp_map_angle_gradient(w, cur, u);
        for (int k = 0; k < 3; ++k) g[k] += gw[k];
      }
    }
    scratch.frame_sum[t] = sum;
  });
  return sum_in_order(scratch.frame_sum, T);
}

}  // namespace motionopt
