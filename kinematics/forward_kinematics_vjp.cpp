// Reverse pass of forward_kinematics (see forward_kinematics.h for the adjoint convention).
//
// Per frame, bodies in reverse order: with d = p_j - p_i, a left perturbation delta of R_i
// moves p_j by delta x d and turns R_j by the same delta, so body i collects
//   g_pos_i += g_pos_j,   g_rot_i += g_rot_j + d x g_pos_j.
// A joint's own dofs see g_rot_j and the adjoint g_joint_j on J itself (J' = J exp(eps)):
// hinge  dL/dtheta = g_rot_j . (R_j a) + g_joint_j . a;  spherical (R_j' = R_j exp(eps),
// eps = 2 vec(conj(J) dJ))  dL/domega = 2 (dJ/domega)^T (J (x) (R_j^T g_rot_j + g_joint_j, 0)).
// The same formula with q_0 gives the root exp map (without g_joint).
#include <tbb/blocked_range.h>

#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/serial_scope.h"

namespace motionopt {

namespace {

// Gradient on an exp map omega whose quaternion q turns a body with world adjoint g_rot,
// plus `g_joint`, an adjoint on q itself in the joint's frame.
// `half_angle_sin` is forward kinematics' (BodyStates::half_angle_sin).
inline Vec3 exp_map_gradient(const Vec3& omega, const Quat& q, double half_angle_sin,
                             const Quat& body_rot, const Vec3& g_rot, const Vec3& g_joint) {
  const Vec3 g_local = body_rot.conjugate() * g_rot + g_joint;
  const Quat h = q * Quat(0.0, g_local.x(), g_local.y(), g_local.z());
  return 2.0 * quat_from_exp_map_vjp(omega, q, half_angle_sin, h.coeffs());
}

}  // namespace

void forward_kinematics_vjp(const Model& model, const MotionParams& params,
                            const BodyStates& states, const BodyAdjoints& adjoints,
                            MotionParams& grad) {
  KinematicsWorkspace workspace;
  forward_kinematics_vjp(model, params, states, adjoints, grad, workspace);
}

void prepare_forward_kinematics_vjp(const Model& model, const MotionParams& params,
                                    const BodyStates& states, const BodyAdjoints& adjoints,
                                    MotionParams& grad, KinematicsWorkspace& workspace) {
  validate_params(model, params, "forward_kinematics_vjp");
  const int frames = params.num_frames();
  const int bodies = model.num_bodies();
  const int dofs = model.num_dofs();
  const size_t size = static_cast<size_t>(frames) * bodies;
  if (states.num_frames != frames || states.num_bodies != bodies || states.pos.size() != size ||
      states.rot.size() != size || states.joint_rot.size() != size ||
      states.half_angle_sin.size() != size)
    throw std::invalid_argument("forward_kinematics_vjp: states: expected " +
                                std::to_string(frames) + " frames of " + std::to_string(bodies) +
                                " bodies (forward_kinematics of params)");
  if (adjoints.num_frames != frames || adjoints.num_bodies != bodies ||
      adjoints.pos.size() != size || adjoints.rot.size() != size ||
      (!adjoints.joint_rot.empty() && adjoints.joint_rot.size() != size))
    throw std::invalid_argument("forward_kinematics_vjp: adjoints: expected " +
                                std::to_string(frames) + " frames of " + std::to_string(bodies) +
                                " bodies");
  if (grad.root_pos.rows() != frames || grad.root_pos.cols() != 3 ||
      grad.root_exp_map.rows() != frames || grad.root_exp_map.cols() != 3 ||
      grad.joint_dof.rows() != frames || grad.joint_dof.cols() != dofs)
    grad = MotionParams::zeros(frames, dofs);
  // Every dof belongs to exactly one joint and is written by the frame pass: no zeroing.
  if (workspace.frame_adjoints.size() < 2 * size) workspace.frame_adjoints.resize(2 * size);
}

void forward_kinematics_vjp_frame(const Model& model, const MotionParams& params,
                                  const BodyStates& states, const BodyAdjoints& adjoints, int t,
                                  MotionParams& grad, KinematicsWorkspace& workspace) {
  const int bodies = model.num_bodies();
  const std::vector<KinematicLink>& links = model.links();
  const size_t base = static_cast<size_t>(t) * bodies;
  Vec3* g_pos = workspace.frame_adjoints.data() + 2 * base;
  Vec3* g_rot = g_pos + bodies;
  const Vec3* pos = states.pos.data() + base;
  const Quat* rot = states.rot.data() + base;
  const Quat* joint_rot = states.joint_rot.data() + base;
  const double* half_sin = states.half_angle_sin.data() + base;
  for (int b = 0; b < bodies; ++b) {
    g_pos[b] = adjoints.pos[base + b];
    g_rot[b] = adjoints.rot[base + b];
  }
  const Vec3* g_joint = adjoints.joint_rot.empty() ? nullptr : adjoints.joint_rot.data() + base;
  const double* dof = params.joint_dof.row(t).data();
  double* dof_grad = grad.joint_dof.row(t).data();
  for (int j = bodies - 1; j >= 1; --j) {
    const KinematicLink& link = links[j];
    switch (link.joint) {
      case JointType::kHinge:
        // A hinge's own rotation leaves its axis fixed: J^-1 a = a.
        dof_grad[link.dof_offset] = g_rot[j].dot(rot[j] * link.hinge_axis);
        if (g_joint) dof_grad[link.dof_offset] += g_joint[j].dot(link.hinge_axis);
        break;
      case JointType::kSpherical: {
        const double* d = dof + link.dof_offset;
        const Vec3 g = exp_map_gradient(Vec3(d[0], d[1], d[2]), joint_rot[j], half_sin[j], rot[j],
                                        g_rot[j], g_joint ? g_joint[j] : Vec3::Zero());
        dof_grad[link.dof_offset] = g.x();
        dof_grad[link.dof_offset + 1] = g.y();
        dof_grad[link.dof_offset + 2] = g.z();
        break;
      }
      default:
        break;
    }
    const int i = link.parent;
    g_rot[i] += g_rot[j] + (pos[j] - pos[i]).cross(g_pos[j]);
    g_pos[i] += g_pos[j];
  }
  grad.root_pos.row(t) = g_pos[0].transpose();
  const Vec3 omega = params.root_exp_map.row(t).transpose();
  grad.root_exp_map.row(t) =
      exp_map_gradient(omega, rot[0], half_sin[0], rot[0], g_rot[0], Vec3::Zero()).transpose();
}

void forward_kinematics_vjp(const Model& model, const MotionParams& params,
                            const BodyStates& states, const BodyAdjoints& adjoints,
                            MotionParams& grad, KinematicsWorkspace& workspace) {
  prepare_forward_kinematics_vjp(model, params, states, adjoints, grad, workspace);
  parallel_for_unless_serial(tbb::blocked_range<int>(0, params.num_frames(), 8),
                             [&](const tbb::blocked_range<int>& range) {
                               for (int t = range.begin(); t != range.end(); ++t)
                                 forward_kinematics_vjp_frame(model, params, states, adjoints, t,
                                                              grad, workspace);
                             });
}

}  // namespace motionopt
