#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_example_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("example", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("example: not yet available"); });
}

}  // namespace motionopt
