// A motion as files store it (PARC ms layout): per frame root position, root rotation,
// one local joint rotation per non-root body, per-body contacts.
#pragma once

#include <string>
#include <vector>

#include "kinematics/model.h"

namespace motionopt {

enum class LoopMode { kClamp = 0, kWrap = 1 };

struct MotionFrames {
  double fps = 30.0;
  LoopMode loop_mode = LoopMode::kClamp;
  std::vector<Vec3> root_pos;                 // T, world
  std::vector<Quat> root_rot;                 // T, world
  std::vector<std::vector<Quat>> joint_rot;   // T x (B-1): local joint rotation J_j, j >= 1
  std::vector<std::vector<double>> contacts;  // T x B in [0, 1]; empty: no labels

  int num_frames() const { return static_cast<int>(root_pos.size()); }
};

// The optimised variables, T frames: row-major so that row t is one frame.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
struct MotionParams {
  RowMatrix root_pos;      // T by 3, world
  RowMatrix root_exp_map;  // T by 3, world
  RowMatrix joint_dof;     // T by D, dof layout of the Model (hinge angle / exp map)

  int num_frames() const { return static_cast<int>(root_pos.rows()); }
  static MotionParams zeros(int num_frames, int num_dofs);
};

// Joint rotation of one body from its slice of the dof vector, and back (SPEC).
Quat joint_rotation_from_dofs(const Body& body, const double* dofs);
void dofs_from_joint_rotation(const Body& body, const Quat& rotation, double* dofs);

// Root exp map and joint dofs from the stored rotations (validates the motion first).
MotionParams params_from_motion(const Model& model, const MotionFrames& motion);
// Root and joint rotations from the params; fps, loop mode and contacts from `like`.
MotionFrames motion_from_params(const Model& model, const MotionParams& params,
                                const MotionFrames& like);

// Checks shapes against the model (contacts, when present, one value per body: expand
// per-contact-body columns first); finite values and non-zero quaternions. Throws
// std::invalid_argument whose message starts with `what` and the field.
void validate_motion(const Model& model, const MotionFrames& motion, const std::string& what);
// Checks the shapes of params against the model: root_pos T by 3, root_exp_map T by 3,
// joint_dof T by num_dofs. Throws std::invalid_argument whose message starts with `what`.
// `what` is a C string so that the check allocates nothing when the params are valid.
void validate_params(const Model& model, const MotionParams& params, const char* what);

}  // namespace motionopt
