#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_batch_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("batch", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("batch: not yet available"); });
}

}  // namespace motionopt
