#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_simplify_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("simplify", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("simplify: not yet available"); });
}

}  // namespace motionopt
