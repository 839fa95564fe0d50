#include "kinematics/motion.h"

#include <stdexcept>

namespace motionopt {

MotionParams MotionParams::zeros(int num_frames, int num_dofs) {
  MotionParams params;
  params.root_pos = RowMatrix::Zero(num_frames, 3);
  params.root_exp_map = RowMatrix::Zero(num_frames, 3);
  params.joint_dof = RowMatrix::Zero(num_frames, num_dofs);
  return params;
}

Quat joint_rotation_from_dofs(const Body& body, const double* dofs) {
  switch (body.joint) {
    case JointType::kHinge:
      return hinge_rotation(body.hinge_axis, dofs[0]);
    case JointType::kSpherical:
      return quat_from_exp_map(Vec3(dofs[0], dofs[1], dofs[2]));
    case JointType::kRoot:
    case JointType::kFixed:
      break;
  }
  return Quat::Identity();
}

void dofs_from_joint_rotation(const Body& body, const Quat& rotation, double* dofs) {
  switch (body.joint) {
    case JointType::kHinge:
      dofs[0] = hinge_angle(body.hinge_axis, rotation);
      break;
    case JointType::kSpherical: {
      const Vec3 omega = exp_map_from_quat(rotation);
      dofs[0] = omega.x();
      dofs[1] = omega.y();
      dofs[2] = omega.z();
      break;
    }
    case JointType::kRoot:
    case JointType::kFixed:
      break;
  }
}

void validate_motion(const Model& model, const MotionFrames& motion, const std::string& what) {
  auto fail = [&](const std::string& field, const std::string& message) {
    throw std::invalid_argument(what + ": " + field + ": " + message);
  };
  const int frames = motion.num_frames();
  const int bodies = model.num_bodies();
  if (!(motion.fps > 0.0))
    fail("fps", "expected a positive number, got " + std::to_string(motion.fps));
  if (static_cast<int>(motion.root_rot.size()) != frames)
    fail("root_rot", "expected " + std::to_string(frames) + " frames (as root_pos), got " +
                         std::to_string(motion.root_rot.size()));
  if (static_cast<int>(motion.joint_rot.size()) != frames)
    fail("joint_rot", "expected " + std::to_string(frames) + " frames (as root_pos), got " +
                          std::to_string(motion.joint_rot.size()));
  for (int t = 0; t < frames; ++t) {
    const std::string frame = " frame " + std::to_string(t);
    if (!motion.root_pos[t].allFinite()) fail("root_pos", "non-finite value at" + frame);
    if (!motion.root_rot[t].coeffs().allFinite() || motion.root_rot[t].norm() < 1e-6)
      fail("root_rot", "expected a non-zero finite quaternion at" + frame);
    if (static_cast<int>(motion.joint_rot[t].size()) != bodies - 1)
      fail("joint_rot", "expected " + std::to_string(bodies - 1) +
                            " rotations (bodies minus root) at" + frame + ", got " +
                            std::to_string(motion.joint_rot[t].size()));
    for (const Quat& q : motion.joint_rot[t])
      if (!q.coeffs().allFinite() || q.norm() < 1e-6)
        fail("joint_rot", "expected non-zero finite quaternions at" + frame);
  }
  if (!motion.contacts.empty()) {
    if (static_cast<int>(motion.contacts.size()) != frames)
      fail("contacts", "expected " + std::to_string(frames) + " frames, got " +
                           std::to_string(motion.contacts.size()));
    for (int t = 0; t < frames; ++t)
      if (static_cast<int>(motion.contacts[t].size()) != bodies)
        fail("contacts", "expected " + std::to_string(bodies) + " values (one per body) at frame " +
                             std::to_string(t) + ", got " +
                             std::to_string(motion.contacts[t].size()));
  }
}

void validate_params(const Model& model, const MotionParams& params, const char* what) {
  const int frames = params.num_frames();
  if (params.root_pos.cols() != 3 || params.root_exp_map.rows() != frames ||
      params.root_exp_map.cols() != 3 || params.joint_dof.rows() != frames ||
      params.joint_dof.cols() != model.num_dofs())
    throw std::invalid_argument(
        std::string(what) + ": params: expected root_pos T by 3, root_exp_map T by 3, joint_dof T by " +
        std::to_string(model.num_dofs()) + " (T = " + std::to_string(frames) + "), got " +
        std::to_string(params.root_pos.cols()) + " columns, " +
        std::to_string(params.root_exp_map.rows()) + " by " +
        std::to_string(params.root_exp_map.cols()) + ", " +
        std::to_string(params.joint_dof.rows()) + " by " + std::to_string(params.joint_dof.cols()));
}

MotionParams params_from_motion(const Model& model, const MotionFrames& motion) {
  validate_motion(model, motion, "params_from_motion");
  const int frames = motion.num_frames();
  MotionParams params = MotionParams::zeros(frames, model.num_dofs());
  for (int t = 0; t < frames; ++t) {
    params.root_pos.row(t) = motion.root_pos[t].transpose();
    params.root_exp_map.row(t) = exp_map_from_quat(motion.root_rot[t]).transpose();
    double* dofs = params.joint_dof.row(t).data();
    for (int j = 1; j < model.num_bodies(); ++j) {
      const Body& body = model.body(j);
      if (body.num_dofs > 0)
        dofs_from_joint_rotation(body, motion.joint_rot[t][j - 1], dofs + body.dof_offset);
    }
  }
  return params;
}

MotionFrames motion_from_params(const Model& model, const MotionParams& params,
                                const MotionFrames& like) {
  validate_params(model, params, "motion_from_params");
  const int frames = params.num_frames();
  MotionFrames motion;
  motion.fps = like.fps;
  motion.loop_mode = like.loop_mode;
  motion.contacts = like.contacts;
  motion.root_pos.resize(frames);
  motion.root_rot.resize(frames);
  motion.joint_rot.assign(frames, std::vector<Quat>(model.num_bodies() - 1, Quat::Identity()));
  for (int t = 0; t < frames; ++t) {
    motion.root_pos[t] = params.root_pos.row(t).transpose();
    motion.root_rot[t] = quat_from_exp_map(params.root_exp_map.row(t).transpose());
    const double* dofs = params.joint_dof.row(t).data();
    for (int j = 1; j < model.num_bodies(); ++j) {
      const Body& body = model.body(j);
      motion.joint_rot[t][j - 1] = joint_rotation_from_dofs(body, dofs + body.dof_offset);
    }
  }
  return motion;
}

}  // namespace motionopt
