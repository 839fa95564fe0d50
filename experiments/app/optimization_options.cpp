#include "experiments/app/optimization_options.h"

#include <filesystem>

#include "experiments/app/contact_options.h"

namespace motionopt {

OptimizationOptions optimization_options(const Config& config, const std::string& motion_path,
                                         bool print_progress, const std::string& fallback_name) {
  OptimizationOptions options;
  // config.cpp admits only "adam" and "lbfgs".
  options.optimizer = config.optimizer == "lbfgs" ? Optimizer::kLbfgs : Optimizer::kAdam;
  options.num_iters = config.num_iters;
  options.stop_at_total = config.stop_at_total;
  options.lbfgs_smoothing = config.lbfgs_smoothing;
  options.step_size = config.step_size;
  options.weights = config.weights;
  options.contact = contact_model_options(config);
  options.exp_name = !config.exp_name.empty() ? config.exp_name
                     : !motion_path.empty()   ? std::filesystem::path(motion_path).stem().string()
                                              : fallback_name;
  options.use_wandb = config.use_wandb;
  options.log_file = config.log_file;
  options.print_progress = print_progress;
  return options;
}

}  // namespace motionopt
