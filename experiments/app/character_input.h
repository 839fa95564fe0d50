// The character for a command: its MJCF model and the body-local sample points.
#pragma once

#include <string>

#include "experiments/app/config.h"
#include "kinematics/model.h"
#include "optim/body_point_layout.h"

namespace motionopt {

// Throws UsageError when the file is missing (std::runtime_error when it is malformed).
Model load_character_model(const std::string& path);

// config.body_points_file when set, else PARC's sampling with config.char_point_samples.
BodyPoints character_body_points(const Model& model, const Config& config);

}  // namespace motionopt
