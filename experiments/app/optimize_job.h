// `motionopt optimize` and `motionopt simplify` as a library call: load the character,
// motion, terrain and constraints the config and flags name, run the optimizer, write the
// result and its summary.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "experiments/app/config.h"
#include "experiments/app/motion_metrics.h"
#include "optim/joint_limit_term.h"
#include "optim/contact_label_cleanup.h"
#include "optim/loss_type.h"

namespace motionopt {

enum class OutputFormat { kByExtension, kMimicKit };

struct OptimizeRequest {
  Config config;
  std::string motion_path;       // else config.motions_yaml_path
  std::string char_path;         // else config.char_model
  std::string terrain_path;      // else config.terrain.file, else the motion's terrain_data
  std::string constraints_path;  // --constraints
  std::string out_path;          // else <output_folder_path>/<stem>_opt.pkl
  std::string summary_path;      // empty: none
  OutputFormat format = OutputFormat::kByExtension;
  bool simplified = false;       // simplified optimization (terms 1-3 + JERK_SIMPLE)
  bool progress = true;          // progress line on a terminal, log lines otherwise
};

struct OptimizeReport {
  std::string motion_path, char_path, terrain_source, out_path;
  LossValues before, after;
  std::vector<LossType> terms;  // the terms the problem computes, in LossType order
  ContactMetrics metrics_before, metrics_after;  // not for simplified runs
  JointLimitCoverage joint_limit_coverage;
  JointLimitViolations joint_limits_before, joint_limits_after;  // every run, whatever the weight
  std::string optimizer = "adam";
  int iterations = 0;
  int evaluations = 0;  // loss + gradient evaluations (L-BFGS: line-search trials too)
  double seconds = 0.0, seconds_per_iter = 0.0;  // the optimizer's loop
  // Wall time of the other phases, to weigh loading against optimizing (summary "timings").
  double character_seconds = 0.0;  // MJCF and body points
  double motion_seconds = 0.0;
  double terrain_seconds = 0.0;  // terrain file and its SDF (grid build or cache load)
  double constraints_seconds = 0.0;
  double finish_seconds = 0.0;   // contact metrics and writing the motion
  std::string backend;           // SDF backend ("none" for simplified)
  int threads = 0;
  int frames = 0, points_per_frame = 0, frame_stride = 1;
  std::string constraints_source;
  int num_constraints = 0;
  nlohmann::json constraint_bodies = nlohmann::json::object();  // name -> {rule, count}
  std::vector<std::string> unruled_constraint_bodies;           // constraints no rule reads
  std::string contact_model = "parc";
  ContactCleanupReport contact_cleanup;  // flickering labels filled or dropped
  nlohmann::json contact_cleanup_json;   // the same, bodies named
  std::string error;             // a numerical failure (the result is the last finite iterate)
};

// The terms a run reports (and logs), in LossType order: 1-9, or 1-3 and JERK_SIMPLE; then
// JOINT_LIMIT; then PLANT when the plant contact model is on.
std::vector<LossType> reported_terms(bool simplified, bool plant);

// Throws UsageError for what the user must fix; std::runtime_error for failures.
OptimizeReport run_optimize(const OptimizeRequest& request);

// {"before": {"ROOT_POS_LOSS": ..., "TOTAL": ...}, "after": {...}, "iterations", "seconds",
//  "seconds_per_iter", "backend", "threads", "metrics_before", "metrics_after", ...}
nlohmann::json to_json(const OptimizeReport& report);
// Every listed term plus TOTAL, by PARC's names.
nlohmann::json losses_to_json(const LossValues& losses, const std::vector<LossType>& terms);

}  // namespace motionopt
