// What `motionopt export` and `motionopt view` both read: the character, one or two motions
// and the terrain (--terrain, else the first motion file's own heightfield).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/terrain.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

struct ViewerCommandInputs {
  Model model;
  MotionFrames motion;
  std::optional<MotionFrames> compare;
  std::optional<Terrain> terrain;
  std::string motion_label, compare_label;  // file stems unless given
};

// Throws UsageError for missing files (the app's loaders), std::runtime_error for bad ones.
ViewerCommandInputs load_viewer_inputs(const std::string& char_path, const std::string& motion_path,
                                       const std::string& compare_path,
                                       const std::string& terrain_path);

// The non-empty ones of `paths` (optional flags left out), for refuse_overwriting_input.
std::vector<std::string> given_paths(const std::vector<std::string>& paths);

}  // namespace motionopt
