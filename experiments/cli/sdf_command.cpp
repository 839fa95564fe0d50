#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_sdf_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("sdf", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("sdf: not yet available"); });
}

}  // namespace motionopt
