#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_fk_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("fk", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("fk: not yet available"); });
}

}  // namespace motionopt
