#include "experiments/cli/viewer_inputs.h"

#include <filesystem>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/terrain_input.h"

namespace motionopt {

ViewerCommandInputs load_viewer_inputs(const std::string& char_path, const std::string& motion_path,
                                       const std::string& compare_path,
                                       const std::string& terrain_path) {
  ViewerCommandInputs in{load_character_model(char_path), {}, std::nullopt, std::nullopt, "", ""};
  MotionFile file = load_motion(motion_path, in.model);
  in.motion = std::move(file.motion);
  in.motion_label = std::filesystem::path(motion_path).stem().string();
  if (!compare_path.empty()) {
    in.compare = load_motion(compare_path, in.model).motion;
    in.compare_label = std::filesystem::path(compare_path).stem().string();
    if (in.compare_label == in.motion_label) in.compare_label += " (compare)";
  }
  in.terrain = clip_terrain(terrain_path, file.terrain, motion_path);
  if (in.terrain) require_terrain_mesh(*in.terrain, "drawing the terrain (view, export)");
  return in;
}

std::vector<std::string> given_paths(const std::vector<std::string>& paths) {
  std::vector<std::string> given;
  for (const std::string& path : paths) {
    if (!path.empty()) given.push_back(path);
  }
  return given;
}

}  // namespace motionopt
