// motionopt simplify --config CFG [--motion M] [--char C] [--out O] [--summary S.json]
#include "experiments/cli/optimize_flags.h"

namespace motionopt {

void add_simplify_command(CLI::App& app) {
  auto flags = std::make_shared<OptimizeFlags>();
  CLI::App* command = app.add_subcommand(
      "simplify",
      "Simplified optimization: stay close to the input, remove jerk; no terrain "
      "(PARC's simplified_motion_optimization)");
  add_optimize_flags(*command, *flags, true);
  command->callback([flags]() { run_optimize_command(*flags, true); });
}

}  // namespace motionopt
