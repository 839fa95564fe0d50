#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_constraints_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("constraints", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("constraints: not yet available"); });
}

}  // namespace motionopt
