#include "optim/optimization_logger.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace motionopt {

std::string progress_line(const std::string& name, int iteration, int total, double elapsed,
                          const LossValues& losses, const std::vector<LossType>& terms) {
  const double eta = iteration > 0 && total > 0 ? elapsed / iteration * (total - iteration) : 0.0;
  char buffer[256];
  std::string line = name;
  std::snprintf(buffer, sizeof(buffer), ": iter %d/%d  TOTAL %.6g", iteration, total,
                losses.total());
  line += buffer;
  if (std::find(terms.begin(), terms.end(), LossType::kPenetration) != terms.end()) {
    std::snprintf(buffer, sizeof(buffer), "  %s %.6g", loss_type_name(LossType::kPenetration),
                  losses[LossType::kPenetration]);
    line += buffer;
  }
  std::snprintf(buffer, sizeof(buffer), "  %.2fs  eta %.1fs", elapsed, eta);
  return line + buffer;
}

OptimizationLogger::OptimizationLogger(const LoggerOptions& options) : options_(options) {
  terminal_ = isatty(STDERR_FILENO) != 0;
  if (!options_.log_file.empty()) {
    file_.open(options_.log_file, std::ios::out | std::ios::trunc);
    if (!file_)
      throw std::runtime_error(options_.log_file + ": cannot open the log file for writing");
  }
  if (options_.use_wandb && options_.print) {
    std::fprintf(stderr,
                 "use_wandb: W&B is not linked into C++; replay %s with "
                 "experiments/scripts/wandb_replay.py\n",
                 options_.log_file.empty() ? "a log_file" : options_.log_file.c_str());
  }
}

OptimizationLogger::~OptimizationLogger() {
  if (progress_open_) std::fputc('\n', stderr);
}

void OptimizationLogger::log(int iteration, double elapsed, const LossValues& losses,
                             const std::vector<LossType>& terms) {
  if (file_) {
    nlohmann::ordered_json j;
    if (!options_.exp_name.empty()) j["exp_name"] = options_.exp_name;
    j["Iteration"] = iteration;
    j["Time (min)"] = elapsed / 60.0;
    j["TOTAL WEIGHTED LOSS"] = losses.total();
    for (LossType t : terms) j[loss_type_name(t)] = losses[t];
    file_ << j.dump() << '\n';
    file_.flush();
  }
  if (!options_.print) return;
  const std::string name = options_.exp_name.empty() ? "optimize" : options_.exp_name;
  if (terminal_) {
    const std::string line =
        progress_line(name, iteration, options_.total_iterations, elapsed, losses, terms);
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    progress_open_ = true;
  } else {
    std::string line = name + ": iter " + std::to_string(iteration) + " time " +
                       std::to_string(elapsed) + " s TOTAL " + std::to_string(losses.total());
    for (LossType t : terms)
      line += std::string(" ") + loss_type_name(t) + " " + std::to_string(losses[t]);
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void OptimizationLogger::finish(const std::string& message) {
  if (!options_.print) return;
  if (progress_open_) {
    std::fputc('\n', stderr);
    progress_open_ = false;
  }
  if (!message.empty()) std::fprintf(stderr, "%s\n", message.c_str());
}

}  // namespace motionopt
