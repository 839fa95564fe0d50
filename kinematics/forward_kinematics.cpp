#include "kinematics/forward_kinematics.h"

#include <tbb/blocked_range.h>

#include <algorithm>

#include "kinematics/serial_scope.h"

namespace motionopt {

void BodyStates::resize(int frames, int bodies) {
  num_frames = frames;
  num_bodies = bodies;
  const size_t n = static_cast<size_t>(frames) * bodies;
  pos.resize(n);
  rot.resize(n);
  joint_rot.resize(n);
  half_angle_sin.resize(n);
}

void BodyAdjoints::resize_and_zero(int frames, int bodies) {
  num_frames = frames;
  num_bodies = bodies;
  const size_t n = static_cast<size_t>(frames) * bodies;
  pos.assign(n, Vec3::Zero());
  rot.assign(n, Vec3::Zero());
  joint_rot.assign(n, Vec3::Zero());
}

namespace {

// Frames are independent, so any split over threads gives the same bits.
template <typename Fn>
void for_each_frame(int num_frames, const Fn& fn) {
  parallel_for_unless_serial(tbb::blocked_range<int>(0, num_frames, 8),
                             [&](const tbb::blocked_range<int>& range) {
                               for (int t = range.begin(); t != range.end(); ++t) fn(t);
                             });
}

// One frame of the chain: set_joints(t, pos, rot, joint_rot) writes the root pose (pos[0],
// rot[0]) and the joint rotations J_j (j >= 1) of frame t; the chain then gives the world pose
// of every body.
template <typename SetJoints>
void propagate_frame(const Model& model, int t, BodyStates& states, const SetJoints& set_joints) {
  const int bodies = model.num_bodies();
  const std::vector<KinematicLink>& links = model.links();
  const size_t base = static_cast<size_t>(t) * bodies;
  Vec3* pos = states.pos.data() + base;
  Quat* rot = states.rot.data() + base;
  Quat* joint_rot = states.joint_rot.data() + base;
  joint_rot[0] = Quat::Identity();
  set_joints(t, pos, rot, joint_rot);
  for (int j = 1; j < bodies; ++j) {
    const KinematicLink& link = links[j];
    const Quat& parent_rot = rot[link.parent];
    pos[j] = pos[link.parent] + parent_rot * link.local_pos;
    rot[j] = parent_rot * (link.local_rot * joint_rot[j]);
  }
}

template <typename SetJoints>
void propagate_frames(const Model& model, int num_frames, BodyStates& states,
                      const SetJoints& set_joints) {
  states.resize(num_frames, model.num_bodies());
  for_each_frame(num_frames, [&](int t) { propagate_frame(model, t, states, set_joints); });
}

// The root pose and joint rotations of frame t from optimizer parameters.
struct ParamsJoints {
  const Model& model;
  const MotionParams& params;
  BodyStates& states;  // for half_angle_sin
  void operator()(int t, Vec3* pos, Quat* rot, Quat* joint_rot) const {
    const std::vector<KinematicLink>& links = model.links();
    const int bodies = model.num_bodies();
    double* half_sin = states.half_angle_sin.data() + static_cast<size_t>(t) * bodies;
    pos[0] = params.root_pos.row(t).transpose();
    rot[0] = quat_from_exp_map(params.root_exp_map.row(t).transpose(), &half_sin[0]);
    const double* dofs = params.joint_dof.row(t).data();
    for (int j = 1; j < bodies; ++j) {
      const KinematicLink& link = links[j];
      const double* d = dofs + link.dof_offset;
      half_sin[j] = 0.0;
      switch (link.joint) {
        case JointType::kHinge:
          joint_rot[j] = hinge_rotation(link.hinge_axis, d[0]);
          break;
        case JointType::kSpherical:
          joint_rot[j] = quat_from_exp_map(Vec3(d[0], d[1], d[2]), &half_sin[j]);
          break;
        default:
          joint_rot[j] = Quat::Identity();
      }
    }
  }
};

}  // namespace

void forward_kinematics(const Model& model, const MotionParams& params, BodyStates& states) {
  validate_params(model, params, "forward_kinematics");
  propagate_frames(model, params.num_frames(), states, ParamsJoints{model, params, states});
}

void forward_kinematics_frame(const Model& model, const MotionParams& params, int t,
                              BodyStates& states) {
  propagate_frame(model, t, states, ParamsJoints{model, params, states});
}

void forward_kinematics(const Model& model, const MotionFrames& motion, BodyStates& states) {
  validate_motion(model, motion, "forward_kinematics");
  const int bodies = model.num_bodies();
  propagate_frames(model, motion.num_frames(), states,
                   [&](int t, Vec3* pos, Quat* rot, Quat* joint_rot) {
                     pos[0] = motion.root_pos[t];
                     // Files store float32 quaternions: normalise so that rotating vectors
                     // stays exact.
                     rot[0] = motion.root_rot[t].normalized();
                     for (int j = 1; j < bodies; ++j)
                       joint_rot[j] = motion.joint_rot[t][j - 1].normalized();
                   });
  // No exp maps here: nothing stale from an earlier call on the same states.
  std::fill(states.half_angle_sin.begin(), states.half_angle_sin.end(), 0.0);
}

}  // namespace motionopt
