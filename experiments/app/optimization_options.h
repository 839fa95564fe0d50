// The config as the optimizer's options. The command line (optimize_job) and the Python
// module both build their runs here, so a config key reaches both or neither.
#pragma once

#include <string>

#include "experiments/app/config.h"
#include "optim/motion_optimization.h"

namespace motionopt {

// optimizer, num_iters, step_size, stop_at_total, the weights, the contact model
// (contact_options.h), use_wandb and log_file from `config`. The run is named by exp_name,
// else by the stem of `motion_path`, else `fallback_name` (a motion with no file).
// on_iteration is left to the caller.
OptimizationOptions optimization_options(const Config& config, const std::string& motion_path,
                                         bool print_progress,
                                         const std::string& fallback_name = "motionopt");

}  // namespace motionopt
