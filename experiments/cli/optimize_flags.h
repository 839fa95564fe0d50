// Flags and run logic shared by `optimize` and `simplify`.
#pragma once

#include "experiments/app/optimize_job.h"
#include "experiments/cli/commands.h"

namespace motionopt {

struct OptimizeFlags {
  ConfigOptions config;
  OptimizeRequest request;
  std::string format = "auto";
  bool quiet = false;
};

// simplify has no terrain or constraints flags.
void add_optimize_flags(CLI::App& command, OptimizeFlags& flags, bool simplified);
// Exit code 1 (after writing the last finite iterate) on a numerical failure.
void run_optimize_command(OptimizeFlags& flags, bool simplified);

}  // namespace motionopt
