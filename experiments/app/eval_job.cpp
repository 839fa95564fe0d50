#include "experiments/app/eval_job.h"

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/contact_options.h"
#include "experiments/app/motion_metrics.h"
#include "experiments/app/optimize_job.h"
#include "experiments/app/terrain_input.h"
#include "experiments/app/usage_error.h"
#include "io/atomic_file.h"
#include "optim/motion_optimization.h"

namespace motionopt {
namespace {

nlohmann::json rows(const RowMatrix& m) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

}  // namespace

nlohmann::json run_eval(const EvalRequest& request) {
  Config config = request.config;
  std::string char_path = request.char_path;
  if (char_path.empty()) {
    if (config.char_model.empty())
      throw UsageError("character: none given (use --char or the config key char_model)");
    char_path = resolve_input_path(config.char_model, config);
  }
  const Model model = load_character_model(char_path);
  MotionFile target = load_motion(request.target_path, model);
  const std::string source_path =
      request.source_path.empty() ? request.target_path : request.source_path;
  MotionFile source = request.source_path.empty() ? target : load_motion(source_path, model);
  // The source's labels as optimize would use them (contact_gap_fill, min_contact_run).
  clean_motion_contacts(config, source.motion);
  if (target.motion.num_frames() != source.motion.num_frames())
    throw UsageError("eval: the target has " + std::to_string(target.motion.num_frames()) +
                     " frames, the source " + std::to_string(source.motion.num_frames()) +
                     "; they must match");
  if (!request.body_points_path.empty()) config.body_points_file = request.body_points_path;
  const BodyPoints body_points = character_body_points(model, config);

  const Terrain terrain = require_clip_terrain(terrain_path_of(request.terrain_path, config),
                                               source.terrain, source_path,
                                               config.terrain.include_visual_geoms);
  const TerrainSdf sdf = make_terrain_sdf(terrain, config.terrain);

  ConstraintSource constraint_source;
  BodyConstraints constraints = choose_body_constraints(config, request.constraints_path, source,
                                                        model, terrain, &constraint_source, &body_points);
  BodyConstraints unused;
  apply_frame_stride(config.frame_stride, source.motion, constraints);
  apply_frame_stride(config.frame_stride, target.motion, unused);

  MotionParams gradient;
  const MotionParams params = params_from_motion(model, target.motion);
  const LossResult result =
      motion_terrain_contact_loss(params, source.motion, body_points, *sdf.sdf, model, config.weights,
                                  constraints, request.grad_path.empty() ? nullptr : &gradient,
                                  contact_model_options(config));
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [type, value] : result.losses) out[loss_type_name(type)] = value;
  out[loss_type_name(LossType::kTotal)] = result.total;
  out["metrics"] = to_json(contact_metrics(model, target.motion, body_points, *sdf.sdf));

  if (!request.grad_path.empty()) {
    const nlohmann::json grad = {{"root_pos", rows(gradient.root_pos)},
                                 {"root_rot_expmap", rows(gradient.root_exp_map)},
                                 {"joint_dof", rows(gradient.joint_dof)}};
    write_file_atomically(request.grad_path, grad.dump() + "\n");
  }
  return out;
}

}  // namespace motionopt
