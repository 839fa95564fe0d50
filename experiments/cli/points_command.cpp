#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_points_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("points", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("points: not yet available"); });
}

}  // namespace motionopt
