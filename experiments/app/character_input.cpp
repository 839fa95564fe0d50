#include "experiments/app/character_input.h"

#include <iostream>

#include "experiments/app/usage_error.h"
#include "geometry/character_points.h"
#if MOTIONOPT_HAVE_SKIN
#include "geometry/skin/skin_points.h"
#endif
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
  if (!config.skin_file.empty()) {
#if MOTIONOPT_HAVE_SKIN
    SkinSamplingOptions skin;
    skin.file = resolve_input_path(config.skin_file, config);
    require_readable_file(skin.file, "char_point_samples.skin");
    skin.joint_to_body = config.skin_body_map;
    skin.y_up = config.skin_y_up;
    skin.num_points = config.skin_num_points;
    skin.points_per_m2 = config.char_point_samples.mesh_points_per_m2;
    skin.seed = config.char_point_samples.seed;
    return sample_skin_points(model, skin);
#else
    throw UsageError("char_point_samples.skin: this build has no glTF reader (tinygltf)");
#endif
  }
  BodyPointSamplingReport report;
  BodyPoints points = sample_body_points(model, config.char_point_samples, &report);
  // Our own one line, never a library's: what the meshes had that sampling left out.
  const std::string summary = report.summary();
  if (!summary.empty()) std::cerr << "motionopt: note: " << summary << "\n";
  return points;
}

}  // namespace motionopt
