// Forward kinematics of a whole motion and its vector-Jacobian product.
//
// FK (SPEC): p_0 = r, R_0 = quat(omega); p_j = p_i + R_i t_j, R_j = R_i L_j J_j(theta).
//
// Rotation adjoints are world-frame 3-vectors: for a scalar loss L and body rotation R,
// the adjoint g satisfies dL = g . delta for R' = exp([delta]x) R. A world-frame vector
// composes along the chain by plain addition (a parent's adjoint is the sum of its
// children's, plus the lever-arm term from positions), needs no normalisation constraint
// and no 4-vector projection, and matches how angle gradients come out of the loss terms.
#pragma once


#include <vector>

#include "kinematics/motion.h"

namespace motionopt {

// FK output for T frames and B bodies, frame-major: index t * B + b.
struct BodyStates {
  int num_frames = 0;
  int num_bodies = 0;
  std::vector<Vec3> pos;   // world
  std::vector<Quat> rot;   // world, unit
  // Local joint rotations J_tj (index t * B + j; identity for the root), kept for the VJP
  // and for JOINT_ROT.
  std::vector<Quat> joint_rot;
  // sin of half the wrapped exp-map angle of the root (t * B) and of each spherical joint, from
  // forward kinematics of params, so that the VJP need not recompute it (0 elsewhere).
  std::vector<double> half_angle_sin;

  const Vec3& position(int t, int b) const { return pos[t * num_bodies + b]; }
  const Quat& rotation(int t, int b) const { return rot[t * num_bodies + b]; }
  void resize(int frames, int bodies);
};

// Adjoints of a scalar with respect to BodyStates, same layout.
struct BodyAdjoints {
  int num_frames = 0;
  int num_bodies = 0;
  std::vector<Vec3> pos;   // dL/dp_tb, world
  std::vector<Vec3> rot;   // world-frame rotation adjoint (see above)
  // Adjoints of a scalar of the joint rotations themselves (JOINT_ROT), for J' = J exp(eps)
  // in the joint's frame: the reverse pass adds them where it meets each joint, which saves
  // the term an exp-map Jacobian of its own. Empty: none.
  std::vector<Vec3> joint_rot;
  void resize_and_zero(int frames, int bodies);
};

// Scratch of forward_kinematics_vjp, kept by the caller and passed to every call so that
// repeated calls allocate nothing after the first. It holds each frame's accumulated
// adjoints (2 B vectors per frame), sized by the calling thread before the parallel loop:
// per-thread scratch would be allocated lazily by whichever worker first joins a loop,
// which may be any later call.
struct KinematicsWorkspace {
  std::vector<Vec3> frame_adjoints;
};

// Parallel over frames (TBB); results do not depend on the thread count.
void forward_kinematics(const Model& model, const MotionParams& params, BodyStates& states);
// Frame t of the above, bit for bit, for callers that fuse it with their own per-frame work:
// `params` must be valid for `model` and `states` sized for them (BodyStates::resize).
void forward_kinematics_frame(const Model& model, const MotionParams& params, int t,
                              BodyStates& states);
// Same from stored quaternions (root_rot and joint_rot of a motion file, normalised first;
// hinge rotations are used as stored, not projected onto the axis).
void forward_kinematics(const Model& model, const MotionFrames& motion, BodyStates& states);

// Gradient of the scalar with respect to params, given adjoints on the FK output of
// `params` (`states` must be forward_kinematics(model, params)). Overwrites `grad`
// (resized like params). Parallel over frames, bit-identical for any thread count.
// Exact derivative of forward_kinematics(model, params): it includes the exp map ->
// quaternion Jacobian of the root and spherical joints (zero inside PARC's identity cut-off,
// as PyTorch gives, also where a wrapped angle near 2 pi k falls inside it).
void forward_kinematics_vjp(const Model& model, const MotionParams& params,
                            const BodyStates& states, const BodyAdjoints& adjoints,
                            MotionParams& grad);
// Same, with the scratch in `workspace` (no allocation once it has served a call).
void forward_kinematics_vjp(const Model& model, const MotionParams& params,
                            const BodyStates& states, const BodyAdjoints& adjoints,
                            MotionParams& grad, KinematicsWorkspace& workspace);
// The same in two parts, for callers that fuse each frame with their own per-frame work:
// `prepare` checks the sizes (throws as above) and sizes `grad` and `workspace`; then
// `frame` writes frame t's gradient rows, bit for bit those of the whole call. Frames may run
// in any order and on any threads, once adjoints of their own frame are final.
void prepare_forward_kinematics_vjp(const Model& model, const MotionParams& params,
                                    const BodyStates& states, const BodyAdjoints& adjoints,
                                    MotionParams& grad, KinematicsWorkspace& workspace);
void forward_kinematics_vjp_frame(const Model& model, const MotionParams& params,
                                  const BodyStates& states, const BodyAdjoints& adjoints, int t,
                                  MotionParams& grad, KinematicsWorkspace& workspace);

}  // namespace motionopt
