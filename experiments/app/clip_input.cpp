#include "experiments/app/clip_input.h"

#include <cmath>
#include <filesystem>

#include "experiments/app/terrain_input.h"
#include "experiments/app/usage_error.h"
#include "io/json_motion_file.h"
#include "optim/approx_body_constraints.h"

namespace motionopt {

MotionFile load_motion(const std::string& path, const Model& model) {
  require_readable_file(path, "motion");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml" || ext == ".txt")
    throw UsageError("motion: " + path +
                     " is a manifest; optimize takes one motion (use motionopt batch --manifest)");
  return read_motion_file(path, model);
}

void apply_frame_stride(int stride, MotionFrames& motion, BodyConstraints& constraints) {
  if (stride <= 1) return;
  MotionFrames kept = motion;
  kept.root_pos.clear();
  kept.root_rot.clear();
  kept.joint_rot.clear();
  kept.contacts.clear();
  for (int t = 0; t < motion.num_frames(); t += stride) {
    kept.root_pos.push_back(motion.root_pos[t]);
    kept.root_rot.push_back(motion.root_rot[t]);
    kept.joint_rot.push_back(motion.joint_rot[t]);
    if (!motion.contacts.empty()) kept.contacts.push_back(motion.contacts[t]);
  }
  motion = std::move(kept);
  for (auto& body : constraints)
    for (BodyConstraint& c : body) {
      c.start_frame = static_cast<int>(std::ceil(static_cast<double>(c.start_frame) / stride));
      c.end_frame = c.end_frame / stride;  // floor for the non-negative frames we hold
    }
}

ApproxBodyConstraintOptions constraint_options_for(const std::string& projection,
                                                   const std::string& where) {
  ApproxBodyConstraintOptions options;
  if (projection == "parc") {
    options.projection = ConstraintProjection::kParcColumnSgd;
  } else if (projection != "closest") {
    throw UsageError(where + ": unknown projection '" + projection + "' (expected closest or parc)");
  }
  return options;
}

const char* constraint_source_name(ConstraintSource source) {
  switch (source) {
    case ConstraintSource::kNone: return "none";
    case ConstraintSource::kExplicitFile: return "--constraints";
    case ConstraintSource::kConfigFile: return "body_constraints_file";
    case ConstraintSource::kComputed: return "auto_compute_body_constraints";
    case ConstraintSource::kInputFile: return "input misc_data";
  }
  return "?";
}

BodyConstraints choose_body_constraints(const Config& config, const std::string& explicit_path,
                                        const MotionFile& input, const Model& model,
                                        const Terrain& terrain, ConstraintSource* source,
                                        const BodyPoints* body_points) {
  auto from_file = [&](const std::string& path, const char* what) {
    require_readable_file(path, what);
    return read_body_constraints_json(path, model, input.motion.num_frames());
  };
  if (!explicit_path.empty()) {
    *source = ConstraintSource::kExplicitFile;
    return from_file(explicit_path, "constraints");
  }
  if (!config.body_constraints_file.empty()) {
    *source = ConstraintSource::kConfigFile;
    return from_file(resolve_input_path(config.body_constraints_file, config),
                     "body_constraints_file");
  }
  if (config.auto_compute_body_constraints) {
    *source = ConstraintSource::kComputed;
    require_terrain_mesh(terrain, "auto_compute_body_constraints (projecting contacts onto it)");
    ApproxBodyConstraintOptions options =
        constraint_options_for(config.body_constraint_projection, "body_constraint_projection");
    options.body_points = body_points;
    options.sole_height = config.body_constraint_sole_height;
    options.sole_radius = config.body_constraint_sole_radius;
    return compute_approx_body_constraints(input.motion, model, terrain, options);
  }
  if (input.has_body_constraints) {
    *source = ConstraintSource::kInputFile;
    return input.body_constraints;
  }
  *source = ConstraintSource::kNone;
  return {};
}

}  // namespace motionopt
