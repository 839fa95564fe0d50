// `motionopt example --robot`: a hinge-joint humanoid robot as robots are published, and a
// walk for it, all generated here:
//   robot.xml                 27 bodies, one hinge per body below the free root, ranges in
//                             radians, default classes, a visual (contype = conaffinity = 0,
//                             group 1) and a collision geom (group 3) per link on the same
//                             binary STL mesh, explicit inertials, actuators and sensors (the
//                             optimizer ignores them; MuJoCo 2.2 loads the file as it is)
//   meshes/*.stl              link meshes; some are non-manifold as CAD exports are (fins on
//                             an edge, bow ties at a vertex), which a half-edge reader refuses
//   robot_walk.pkl            the walk with its defects: pelvis sunk 6 cm (feet penetrate), the
//                             root drifting (stance feet slide), the waist rolled past its
//                             range and the right elbow bent past its upper limit, jitter
//   robot_walk_clean.pkl      the same walk before the defects
//   robot_ground.obj          the flat ground of robot_walk.pkl's heightfield as a closed mesh
//   robot.yaml                heightfield run: collision geoms, sole constraints, joint limits
//   robot_mesh.yaml           the same on robot_ground.obj with the embree backend
// Deterministic for the seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motionopt {

struct RobotExampleOutputs {
  std::string folder;
  std::string character, motion, clean_motion, mesh_terrain, config, mesh_config;
  std::vector<std::string> files;  // everything written
};

RobotExampleOutputs generate_robot_example(const std::string& folder, std::uint64_t seed);

}  // namespace motionopt
