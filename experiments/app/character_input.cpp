#include "experiments/app/character_input.h"

#include "experiments/app/usage_error.h"
#include "geometry/character_points.h"
#include "io/json_motion_file.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt {

Model load_character_model(const std::string& path) {
  require_readable_file(path, "character");
  return load_mjcf(path);
}

BodyPoints character_body_points(const Model& model, const Config& config) {
  if (!config.body_points_file.empty()) {
    const std::string path = resolve_input_path(config.body_points_file, config);
    require_readable_file(path, "body_points_file");
    return read_body_points_json(path, &model);
  }
  return sample_body_points(model, config.char_point_samples);
}

}  // namespace motionopt
