// Reads PARC reference cases (shared/parc/cases/<name>/) for the kinematics tests.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics/motion.h"

namespace motionopt::testing {

inline std::string shared_dir() { return MOTIONOPT_SHARED_DIR; }
inline std::string humanoid_path() { return shared_dir() + "/parc/humanoid.xml"; }
inline std::vector<std::string> parc_case_names() { return {"sfu", "teaser"}; }

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open");
  return nlohmann::json::parse(file);
}

inline Quat quat_xyzw(const nlohmann::json& q) {
  return Quat(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
}

inline Vec3 vec3(const nlohmann::json& v) {
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

// motion_data of input.json as MotionFrames.
inline MotionFrames motion_from_json(const nlohmann::json& motion_data) {
  MotionFrames motion;
  motion.fps = motion_data["fps"].get<double>();
  for (const auto& p : motion_data["root_pos"]) motion.root_pos.push_back(vec3(p));
  for (const auto& q : motion_data["root_rot"]) motion.root_rot.push_back(quat_xyzw(q));
  for (const auto& frame : motion_data["joint_rot"]) {
    std::vector<Quat> rots;
    for (const auto& q : frame) rots.push_back(quat_xyzw(q));
    motion.joint_rot.push_back(rots);
  }
  if (motion_data.contains("body_contacts") && !motion_data["body_contacts"].is_null())
    for (const auto& frame : motion_data["body_contacts"])
      motion.contacts.push_back(frame.get<std::vector<double>>());
  return motion;
}

}  // namespace motionopt::testing
