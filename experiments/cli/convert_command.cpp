#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_convert_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("convert", "(not yet wired)");
  command->callback([]() { throw std::runtime_error("convert: not yet available"); });
}

}  // namespace motionopt
