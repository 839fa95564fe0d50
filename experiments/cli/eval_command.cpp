#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_eval_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("eval", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("eval: not yet available"); });
}

}  // namespace motionopt
