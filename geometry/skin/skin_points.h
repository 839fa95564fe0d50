// Body points from a skinned character mesh (glTF 2.0 skin, read with tinygltf): the points
// follow the character's own skin rather than its collision primitives.
//
// Bind pose and MJCF zero pose: the skin's vertices are taken in its bind pose (the
// positions as stored, which is what glTF skinning gives when every joint is at its bind
// transform), and that pose must be the MJCF's zero pose with the root at the origin: root
// at (0, 0, 0) with identity rotation, every hinge at 0 and every spherical joint at the
// identity. glTF is y-up; with y_up (the default) its (x, y, z) is read as our z-up
// (x, -z, y). Each point is stored in the frame its body has in that zero pose.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "kinematics/model.h"

namespace motionopt {

struct SkinSamplingOptions {
  std::string file;                                  // .glb or .gltf
  std::map<std::string, std::string> joint_to_body;  // skin joint name -> MJCF body name
  bool y_up = true;
  int num_points = 2048;       // used when points_per_m2 is 0
  double points_per_m2 = 0.0;  // > 0: round(area x this) points, at least one
  std::uint64_t seed = 0;
};

// One list per body (Model order) of body-local points, area-weighted on the skin's
// triangles in bind pose; each point belongs to the body of its dominant joint (the largest
// skin weight at the point, weights interpolated across the triangle). Bodies without skin
// points get none. Throws std::runtime_error naming the file for a file that cannot be read,
// no skinned triangle mesh, missing JOINTS_0/WEIGHTS_0, non-finite positions, or a weighted
// joint that names no body (by name, or through joint_to_body).
std::vector<std::vector<Eigen::Vector3d>> sample_skin_points(const Model& model,
                                                             const SkinSamplingOptions& options);

}  // namespace motionopt
