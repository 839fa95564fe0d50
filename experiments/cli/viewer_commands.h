// `motionopt export` and `motionopt view` (experiments/cli/export_command.cpp and
// view_command.cpp, over io/export). main() calls both.
#pragma once

#include <CLI/CLI.hpp>

namespace motionopt {

void add_export_command(CLI::App& app);
void add_view_command(CLI::App& app);

}  // namespace motionopt
