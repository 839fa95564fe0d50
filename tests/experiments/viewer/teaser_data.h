// Test data: PARC's humanoid and the teaser case (input and PARC's optimized motion),
// read from the JSON copies of the ms files with nlohmann_json (so these tests need no io).
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/heightfield.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/triangle_mesh.h"
#include "kinematics/mjcf_loader.h"
#include "kinematics/motion.h"

namespace motionopt::testing {

inline std::string shared_path(const std::string& relative) {
  return std::string(MOTIONOPT_SHARED_DIR) + "/" + relative;
}

inline Model humanoid() { return load_mjcf(shared_path("parc/humanoid.xml")); }

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return nlohmann::json::parse(in);
}

inline Quat quat_xyzw(const nlohmann::json& q) {
  return Quat(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
}

// "input" or "parc_opt".
inline MotionFrames teaser_motion(const std::string& name) {
  const nlohmann::json m = read_json(shared_path("parc/cases/teaser/" + name + ".json"))["motion_data"];
  MotionFrames motion;
  motion.fps = m["fps"].get<double>();
  motion.loop_mode = m["loop_mode"] == "WRAP" ? LoopMode::kWrap : LoopMode::kClamp;
  for (size_t t = 0; t < m["root_pos"].size(); ++t) {
    const auto& p = m["root_pos"][t];
    motion.root_pos.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    motion.root_rot.push_back(quat_xyzw(m["root_rot"][t]));
    std::vector<Quat> joints;
    for (const auto& q : m["joint_rot"][t]) joints.push_back(quat_xyzw(q));
    motion.joint_rot.push_back(joints);
    if (m["body_contacts"].is_array()) {
      motion.contacts.push_back(m["body_contacts"][t].get<std::vector<double>>());
    }
  }
  return motion;
}

inline Heightfield teaser_heightfield() {
  const nlohmann::json d = read_json(shared_path("parc/cases/teaser/input.json"))["terrain_data"];
  Heightfield hf;
  hf.nx = static_cast<int>(d["hf"].size());
  hf.ny = static_cast<int>(d["hf"][0].size());
  hf.dx = d["dx"].get<double>();
  hf.min_point = Eigen::Vector2d(d["min_point"][0].get<double>(), d["min_point"][1].get<double>());
  for (const auto& row : d["hf"]) {
    for (const auto& h : row) hf.heights.push_back(h.get<double>());
  }
  return hf;
}

// The teaser terrain as geometry's closed blocky mesh.
inline TriangleMesh teaser_terrain_mesh() { return heightfield_to_mesh(teaser_heightfield(), 1.0); }

}  // namespace motionopt::testing
