#include "experiments/app/optimize_job.h"

#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/contact_options.h"
#include "experiments/app/optimization_options.h"
#include "experiments/app/optimized_motion_file.h"
#include "experiments/app/terrain_input.h"
#include "experiments/app/thread_pool_warmup.h"
#include "experiments/app/usage_error.h"
#include "io/atomic_file.h"
#include "kinematics/serial_scope.h"
#include "optim/joint_limit_term.h"
#include "optim/motion_optimization.h"
#include "optim/resolved_constraints.h"

namespace motionopt {
namespace fs = std::filesystem;

std::vector<LossType> reported_terms(bool simplified, bool plant) {
  if (simplified)
    return {LossType::kRootPos, LossType::kRootRot, LossType::kJointRot, LossType::kJerkSimple,
            LossType::kJointLimit};
  std::vector<LossType> terms = {LossType::kRootPos,     LossType::kRootRot,
                                 LossType::kJointRot,    LossType::kSmoothness,
                                 LossType::kPenetration, LossType::kContact,
                                 LossType::kSliding,     LossType::kBodyConstraint,
                                 LossType::kJerk,        LossType::kJointLimit};
  if (plant) terms.push_back(LossType::kPlant);
  return terms;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point& mark) {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - mark).count();
  mark = now;
  return seconds;
}

std::string required_path(const std::string& flag_value, const std::string& config_value,
                          const Config& config, const char* what, const char* flag,
                          const char* key) {
  if (!flag_value.empty()) return flag_value;
  if (!config_value.empty()) return resolve_input_path(config_value, config);
  throw UsageError(std::string(what) + ": none given (use " + flag + " or the config key " + key +
                   ")");
}

MotionFileFormat output_format(const std::string& path, OutputFormat format) {
  if (format == OutputFormat::kMimicKit) return MotionFileFormat::kMimicKit;
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".json") return MotionFileFormat::kJson;
  if (ext == ".pkl") return MotionFileFormat::kParcMs;
  throw UsageError("--out " + path + ": unknown extension (expected .pkl or .json, or give "
                   "--format mimickit)");
}

// Which rule holds each constrained body (summary "body_constraints"), and which bodies
// have constraints that no rule reads (dropped, as PARC drops them).
void describe_constraint_rules(const Model& model, const BodyConstraints& constraints,
                               const BodyPoints& body_points, OptimizeReport& report) {
  if (constraints.empty()) return;
  const ResolvedConstraints resolved = resolve_body_constraints(
      model, constraints, make_body_point_layout(body_points, model.num_bodies()),
      report.frames);
  report.constraint_bodies = nlohmann::json::object();
  for (const ResolvedConstraint& r : resolved.entries) {
    nlohmann::json& body = report.constraint_bodies[model.body(r.body).name];
    body["rule"] = r.kind == ResolvedConstraint::Kind::kSphere ? "sphere"
                   : r.kind == ResolvedConstraint::Kind::kBox  ? "box"
                                                               : "sole";
    body["count"] = body.value("count", 0) + 1;
    if (r.kind == ResolvedConstraint::Kind::kSole)
      body["sole_points"] = static_cast<int>(r.sole_layout_points.size());
  }
  for (int b : resolved.unruled_bodies) report.unruled_constraint_bodies.push_back(model.body(b).name);
}

}  // namespace

nlohmann::json losses_to_json(const LossValues& losses, const std::vector<LossType>& terms) {
  nlohmann::json out = nlohmann::json::object();
  for (LossType t : terms) out[loss_type_name(t)] = losses[t];
  out[loss_type_name(LossType::kTotal)] = losses.total();
  return out;
}

OptimizeReport run_optimize(const OptimizeRequest& request) {
  const Config& config = request.config;
  OptimizeReport report;
  report.char_path = required_path(request.char_path, config.char_model, config, "character",
                                   "--char", "char_model");
  report.motion_path = required_path(request.motion_path, config.motions_yaml_path, config,
                                     "motion", "--motion", "motions_yaml_path");
  report.out_path = request.out_path;
  if (report.out_path.empty()) {
    if (config.output_folder_path.empty())
      throw UsageError("output: none given (use --out or the config key output_folder_path)");
    report.out_path = (fs::path(config.output_folder_path) /
                       (fs::path(report.motion_path).stem().string() + "_opt.pkl"))
                          .string();
  }
  const MotionFileFormat format = output_format(report.out_path, request.format);
  refuse_overwriting_input(report.out_path, {report.motion_path, report.char_path}, false);

  std::unique_ptr<tbb::global_control> thread_limit;
  if (config.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, config.threads);
  report.threads = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));

  auto mark = std::chrono::steady_clock::now();
  const Model model = load_character_model(report.char_path);
  const BodyPoints body_points = character_body_points(model, config);
  report.character_seconds = seconds_since(mark);
  MotionFile input = load_motion(report.motion_path, model);
  // Before anything reads the labels (recomputed body constraints, CONTACT, PLANT).
  report.contact_cleanup = clean_motion_contacts(config, input.motion);
  report.contact_cleanup_json = to_json(
      report.contact_cleanup, model,
      input.motion.contacts.empty() ? 0 : static_cast<int>(input.motion.contacts[0].size()));
  report.motion_seconds = seconds_since(mark);
  // Decided once for the job: a short clip runs without TBB, optimization and metrics alike.
  const bool short_clip = runs_on_one_thread(input.motion.num_frames(), body_points);
  // While the terrain loads. One thread has no workers to start, nor has a short clip.
  std::optional<ThreadPoolWarmup> warmup;
  if (report.threads > 1 && !short_clip) warmup.emplace();

  // Terrain: --terrain, then terrain.file, then the motion file's own heightfield.
  const std::string terrain_path = terrain_path_of(request.terrain_path, config);
  Terrain terrain;
  TerrainSdf sdf;
  if (!request.simplified) {
    terrain = require_clip_terrain(terrain_path, input.terrain, report.motion_path,
                                   config.terrain.include_visual_geoms);
    sdf = make_terrain_sdf(terrain, config.terrain);
    report.terrain_source = terrain.source;
    report.backend = sdf.backend;
  } else {
    report.backend = "none";
  }
  report.terrain_seconds = seconds_since(mark);

  ConstraintSource constraint_source = ConstraintSource::kNone;
  BodyConstraints constraints;
  if (!request.simplified)
    constraints = choose_body_constraints(config, request.constraints_path, input, model,
                                          terrain, &constraint_source, &body_points);
  report.constraints_seconds = seconds_since(mark);
  report.constraints_source = constraint_source_name(constraint_source);
  MotionFrames source = input.motion;
  apply_frame_stride(config.frame_stride, source, constraints);
  report.frame_stride = config.frame_stride;
  for (const auto& body : constraints) report.num_constraints += static_cast<int>(body.size());
  report.frames = source.num_frames();
  if (!request.simplified) describe_constraint_rules(model, constraints, body_points, report);

  const OptimizationOptions options =
      optimization_options(config, report.motion_path, request.progress);
  report.contact_model = config.contact_model;
  report.terms = reported_terms(
      request.simplified, !request.simplified && options.contact.model == ContactModel::kPlant);

  OptimizationReport result;
  mark = std::chrono::steady_clock::now();
  const MotionFrames optimized =
      request.simplified
          ? simplified_motion_optimization(source, model, options, &result)
          : motion_contact_optimization(source, body_points, *sdf.sdf, model, options,
                                        constraints, &result);
  report.seconds = seconds_since(mark);
  report.optimizer = config.optimizer;
  report.iterations = result.iterations;
  report.evaluations = result.evaluations;
  report.seconds_per_iter = report.iterations > 0 ? report.seconds / report.iterations : 0.0;
  report.before = result.initial_losses;
  report.after = result.final_losses;
  report.error = result.error;
  for (const auto& body : body_points) report.points_per_frame += static_cast<int>(body.size());
  report.joint_limit_coverage = joint_limit_coverage(model);
  report.joint_limits_before = joint_limit_violations(model, params_from_motion(model, source));
  report.joint_limits_after = joint_limit_violations(model, result.params);
  if (!request.simplified) {
    std::optional<SerialScope> serial;
    if (short_clip) serial.emplace();
    report.metrics_before = contact_metrics(model, source, body_points, *sdf.sdf);
    report.metrics_after = contact_metrics(model, optimized, body_points, *sdf.sdf);
  }

  const MotionFile output =
      optimized_motion_file(input, optimized, constraints, config.frame_stride);
  WriteOptions write_options;
  write_options.inputs = {report.motion_path, report.char_path};
  if (!terrain_path.empty()) write_options.inputs.push_back(terrain_path);
  write_motion_file(report.out_path, output, model, format, write_options);
  report.finish_seconds = seconds_since(mark);

  if (!request.summary_path.empty())
    write_file_atomically(request.summary_path, to_json(report).dump(2) + "\n");
  return report;
}

nlohmann::json to_json(const OptimizeReport& r) {
  nlohmann::json j = {
      {"motion", r.motion_path},
      {"character", r.char_path},
      {"output", r.out_path},
      {"terrain", r.terrain_source},
      {"before", losses_to_json(r.before, r.terms)},
      {"after", losses_to_json(r.after, r.terms)},
      {"optimizer", r.optimizer},
      {"iterations", r.iterations},
      {"evaluations", r.evaluations},
      {"seconds", r.seconds},
      {"seconds_per_iter", r.seconds_per_iter},
      {"timings",
       {{"character", r.character_seconds},
        {"motion", r.motion_seconds},
        {"terrain_and_sdf", r.terrain_seconds},
        {"body_constraints", r.constraints_seconds},
        {"optimize", r.seconds},
        {"metrics_and_write", r.finish_seconds}}},
      {"backend", r.backend},
      {"threads", r.threads},
      {"frames", r.frames},
      {"points_per_frame", r.points_per_frame},
      {"frame_stride", r.frame_stride},
      {"body_constraints",
       {{"source", r.constraints_source},
        {"count", r.num_constraints},
        {"by_body", r.constraint_bodies},
        {"no_rule", r.unruled_constraint_bodies}}},
      {"contact_model", r.contact_model},
      {"contact_labels", r.contact_cleanup_json}};
  auto limits = [](const JointLimitViolations& v) {
    nlohmann::json out = {{"dof_frames", v.dof_frames}, {"worst_rad", v.worst_rad}};
    if (v.dof_frames > 0) out["worst"] = {{"body", v.worst_body}, {"frame", v.worst_frame}};
    return out;
  };
  j["joint_limits"] = {{"limited_hinges", r.joint_limit_coverage.limited_hinges},
                       {"spherical_bodies_not_limited", r.joint_limit_coverage.spherical_with_ranges},
                       {"before", limits(r.joint_limits_before)},
                       {"after", limits(r.joint_limits_after)}};
  if (r.backend != "none") {
    j["metrics_before"] = to_json(r.metrics_before);
    j["metrics_after"] = to_json(r.metrics_after);
  }
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

}  // namespace motionopt
