// motionopt optimize --config CFG [--motion M] [--char C] [--terrain T] [--out O]
//                    [--summary S.json] [--constraints BC.json] [--format mimickit] [--set k=v]
#include "experiments/cli/optimize_flags.h"

namespace motionopt {

void add_optimize_command(CLI::App& app) {
  auto flags = std::make_shared<OptimizeFlags>();
  CLI::App* command = app.add_subcommand(
      "optimize", "Optimize one motion on its terrain (PARC's motion_contact_optimization)");
  add_optimize_flags(*command, *flags, false);
  command->callback([flags]() { run_optimize_command(*flags, false); });
}

}  // namespace motionopt
