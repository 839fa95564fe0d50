// BVH (Biovision hierarchy) of a motion, for animation tools (Blender, MotionBuilder, BVH
// loaders of retargeting tools).
//
// Hierarchy: one JOINT per MJCF body, named after it, ROOT = body 0; OFFSET = the body's
// position in its parent frame (MJCF body pos); leaf bodies end in an "End Site" at their
// first geom's centre. Channels: the root has Xposition Yposition Zposition Zrotation
// Yrotation Xrotation; every other joint Zrotation Yrotation Xrotation, in degrees. The
// rotation of a joint is its full rotation relative to the parent frame, L_j * J_j (MJCF
// body orientation times joint rotation), so that world = parent * T(offset) * Rz Ry Rx
// reproduces forward kinematics exactly (intrinsic Z, then Y, then X). Angles are unwrapped
// over time (each within 180 deg of the previous frame's) so tools interpolate them well.
//
// Axis convention (BvhAxes): kZUp writes motionopt's frame as it is (x forward, y left,
// z up); kYUp (the default, what most BVH tools expect) rotates the world -90 deg about X
// first: (x, y, z) -> (x, z, -y), applied to offsets, root positions and rotations
// (R -> C R C^T). Lengths are metres times `scale` (100 writes centimetres).
#pragma once

#include <string>

#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

enum class BvhAxes { kYUp, kZUp };

struct BvhExportOptions {
  BvhAxes axes = BvhAxes::kYUp;
  double scale = 1.0;  // metres -> file units
  int precision = 6;   // significant digits of every number
};

// Throws std::invalid_argument (via validate_motion) when the motion does not fit.
std::string bvh_text(const Model& model, const MotionFrames& motion,
                     const BvhExportOptions& options);
void write_bvh_file(const std::string& path, const Model& model, const MotionFrames& motion,
                    const BvhExportOptions& options);

// The rotation Rz(z) * Ry(y) * Rx(x) as angles (x, y, z) in radians, y in [-pi/2, pi/2];
// the inverse of rotation_from_euler_zyx (up to gimbal lock at |y| = pi/2).
Vec3 euler_zyx_from_rotation(const Mat3& rotation);
Mat3 rotation_from_euler_zyx(const Vec3& xyz);

}  // namespace motionopt
