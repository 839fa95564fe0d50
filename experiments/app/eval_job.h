// `motionopt eval`: every term of a target motion against a source motion, as the
// optimizer computes them, and optionally the gradient of TOTAL.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "experiments/app/config.h"

namespace motionopt {

struct EvalRequest {
  Config config;
  std::string char_path;          // else config.char_model
  std::string target_path;        // the motion evaluated
  std::string source_path;        // the reference it is compared with; empty: the target
  std::string terrain_path;       // else config.terrain.file, else the source's terrain_data
  std::string body_points_path;   // else config.body_points_file, else sampled
  std::string constraints_path;   // else as optimize chooses them (from the source file)
  std::string grad_path;          // write {root_pos, root_rot_expmap, joint_dof}; empty: none
};

// {"ROOT_POS_LOSS": ..., ..., "JERK_LOSS": ..., "TOTAL": ..., "metrics": {...}} (metrics of
// the target in metres, as in optimize's summary). Throws UsageError for what the user must
// fix.
nlohmann::json run_eval(const EvalRequest& request);

}  // namespace motionopt
