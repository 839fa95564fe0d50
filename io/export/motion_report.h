// One call for the common report: an input motion beside its optimized result on the
// terrain, with penetration and the loss curve, as a self-contained HTML page. What
// `motionopt view` and the quickstart (README's first command) write.
#pragma once

#include <string>

#include "geometry/signed_distance.h"
#include "geometry/terrain.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

struct MotionReport {
  const Model* model = nullptr;
  const MotionFrames* input = nullptr;      // required
  std::string input_label = "input";
  const MotionFrames* optimized = nullptr;  // may be null: the page then shows one motion
  std::string optimized_label = "optimized";
  const Terrain* terrain = nullptr;         // may be null
  const SignedDistance* sdf = nullptr;      // may be null: no penetration plot
  std::string loss_log_path;                // JSON lines (loss_log.h); empty: no loss plot
  std::string title = "motionopt report";
};

// Writes the page to `out_path` atomically and returns its absolute path. Throws
// std::runtime_error saying how to build the viewer bundle when it is missing, and the
// errors of read_loss_log / viewer_data_json.
std::string write_motion_report(const std::string& out_path, const MotionReport& report);

}  // namespace motionopt
