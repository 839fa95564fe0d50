// PARC's optimization log: every `every` iterations, iteration, elapsed time, TOTAL and every
// computed term. To the terminal as a progress line (iteration, TOTAL, PENETRATION_LOSS when
// computed, elapsed, ETA; see progress_line) when stderr is a terminal, else as plain log lines; to `log_file` (when set) as one JSON object per line, e.g.
//   {"exp_name": "teaser", "Iteration": 25, "Time (min)": 0.001, "TOTAL WEIGHTED LOSS": 81.2,
//    "ROOT_POS_LOSS": 0.01, ...}
// W&B: C++ does not talk to W&B; experiments/scripts/wandb_replay.py replays such a file.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "optim/loss_type.h"

namespace motionopt {

struct LoggerOptions {
  std::string exp_name;
  std::string log_file;    // empty: no file
  bool use_wandb = false;  // only prints how to replay the log into W&B
  bool print = true;       // terminal output at all
  int every = 25;
  int total_iterations = 0;  // for the ETA
};

// The terminal's progress line, e.g.
//   "teaser: iter 25/200  TOTAL 81.2  PENETRATION_LOSS 0.0132  0.50s  eta 3.5s"
// PENETRATION_LOSS only when it is among `terms`; eta 0 before the first iteration.
std::string progress_line(const std::string& name, int iteration, int total_iterations,
                          double elapsed_seconds, const LossValues& losses,
                          const std::vector<LossType>& terms);

class OptimizationLogger {
 public:
  // Throws std::runtime_error naming the file when log_file cannot be opened.
  explicit OptimizationLogger(const LoggerOptions& options);
  ~OptimizationLogger();
  bool due(int iteration) const { return options_.every > 0 && iteration % options_.every == 0; }
  // `terms`: the LossTypes to write besides TOTAL.
  void log(int iteration, double elapsed_seconds, const LossValues& losses,
           const std::vector<LossType>& terms);
  // One final line (and ends the progress line on a terminal).
  void finish(const std::string& message);

 private:
  LoggerOptions options_;
  std::ofstream file_;
  bool terminal_ = false;
  bool progress_open_ = false;
};

}  // namespace motionopt
