#include "kinematics/forward_kinematics.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <stdexcept>

namespace motionopt {

void BodyStates::resize(int frames, int bodies) {
  num_frames = frames;
  num_bodies = bodies;
  const size_t n = static_cast<size_t>(frames) * bodies;
  pos.resize(n);
  rot.resize(n);
  joint_rot.resize(n);
}

void BodyAdjoints::resize_and_zero(int frames, int bodies) {
  num_frames = frames;
  num_bodies = bodies;
  const size_t n = static_cast<size_t>(frames) * bodies;
  pos.assign(n, Vec3::Zero());
  rot.assign(n, Vec3::Zero());
}

namespace {

// Frames are independent, so any split over threads gives the same bits.
template <typename Fn>
void for_each_frame(int num_frames, const Fn& fn) {
  tbb::parallel_for(tbb::blocked_range<int>(0, num_frames, 8),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int t = range.begin(); t != range.end(); ++t) fn(t);
                    });
}

// Chain of one frame once joint rotations J_j (j >= 1) are in joint_rot.
inline void propagate_chain(const std::vector<KinematicLink>& links, Vec3* pos, Quat* rot,
                            const Quat* joint_rot) {
  const int bodies = static_cast<int>(links.size());
  for (int j = 1; j < bodies; ++j) {
    const KinematicLink& link = links[j];
    const Quat& parent_rot = rot[link.parent];
    pos[j] = pos[link.parent] + parent_rot * link.local_pos;
    rot[j] = parent_rot * (link.local_rot * joint_rot[j]);
  }
}

void check_params(const Model& model, const MotionParams& params, const char* what) {
  const int frames = params.num_frames();
  if (params.root_pos.cols() != 3 || params.root_exp_map.rows() != frames ||
      params.root_exp_map.cols() != 3 || params.joint_dof.rows() != frames ||
      params.joint_dof.cols() != model.num_dofs())
    throw std::invalid_argument(std::string(what) +
                                ": params: expected root_pos T by 3, root_exp_map T by 3, "
                                "joint_dof T by " +
                                std::to_string(model.num_dofs()));
}

}  // namespace

void forward_kinematics(const Model& model, const MotionParams& params, BodyStates& states) {
  check_params(model, params, "forward_kinematics");
  const int frames = params.num_frames();
  const int bodies = model.num_bodies();
  states.resize(frames, bodies);
  const std::vector<KinematicLink>& links = model.links();
  for_each_frame(frames, [&](int t) {
    const size_t base = static_cast<size_t>(t) * bodies;
    Vec3* pos = states.pos.data() + base;
    Quat* rot = states.rot.data() + base;
    Quat* joint_rot = states.joint_rot.data() + base;
    const double* dofs = params.joint_dof.row(t).data();
    pos[0] = params.root_pos.row(t).transpose();
    rot[0] = quat_from_exp_map(params.root_exp_map.row(t).transpose());
    joint_rot[0] = Quat::Identity();
    for (int j = 1; j < bodies; ++j) {
      const KinematicLink& link = links[j];
      const double* d = dofs + link.dof_offset;
      switch (link.joint) {
        case JointType::kHinge:
          joint_rot[j] = hinge_rotation(link.hinge_axis, d[0]);
          break;
        case JointType::kSpherical:
          joint_rot[j] = quat_from_exp_map(Vec3(d[0], d[1], d[2]));
          break;
        default:
          joint_rot[j] = Quat::Identity();
      }
    }
    propagate_chain(links, pos, rot, joint_rot);
  });
}

void forward_kinematics(const Model& model, const MotionFrames& motion, BodyStates& states) {
  validate_motion(model, motion, "forward_kinematics");
  const int frames = motion.num_frames();
  const int bodies = model.num_bodies();
  states.resize(frames, bodies);
  const std::vector<KinematicLink>& links = model.links();
  for_each_frame(frames, [&](int t) {
    const size_t base = static_cast<size_t>(t) * bodies;
    Vec3* pos = states.pos.data() + base;
    Quat* rot = states.rot.data() + base;
    Quat* joint_rot = states.joint_rot.data() + base;
    pos[0] = motion.root_pos[t];
    // Files store float32 quaternions: normalise so that rotating vectors stays exact.
    rot[0] = motion.root_rot[t].normalized();
    joint_rot[0] = Quat::Identity();
    for (int j = 1; j < bodies; ++j) joint_rot[j] = motion.joint_rot[t][j - 1].normalized();
    propagate_chain(links, pos, rot, joint_rot);
  });
}

}  // namespace motionopt
