// The config's contact keys (contact_model, plant_blend_frames, contact_gap_fill,
// min_contact_run) as the optimizer's options, and the label cleanup applied to a clip.
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/app/config.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"
#include "optim/contact_label_cleanup.h"
#include "optim/contact_model.h"

namespace motionopt {

ContactModelOptions contact_model_options(const Config& config);
ContactCleanupOptions contact_cleanup_options(const Config& config);

// Cleans the motion's labels in place as the config says (nothing with the defaults).
ContactCleanupReport clean_motion_contacts(const Config& config, MotionFrames& motion);

// {"gaps_filled", "frames_filled", "runs_dropped", "frames_dropped", "changes": [{"body",
// "first_frame", "last_frame", "action": "filled" | "dropped"}]}; label columns are named by
// body (per-body labels) or by contact body.
nlohmann::json to_json(const ContactCleanupReport& report, const Model& model, int columns);

}  // namespace motionopt
