#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_optimize_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("optimize", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("optimize: not yet available"); });
}

}  // namespace motionopt
