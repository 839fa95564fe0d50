// Each subcommand of `motionopt` lives in its own file and registers itself here.
// A subcommand's callback throws UsageError for what the user must fix (exit code 2) and
// any other std::exception for a failure of the job itself (exit code 1).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace motionopt {

void add_optimize_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_fk_command(CLI::App& app);
void add_constraints_command(CLI::App& app);
void add_points_command(CLI::App& app);
void add_sdf_command(CLI::App& app);
void add_simplify_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_batch_command(CLI::App& app);
void add_example_command(CLI::App& app);

// Options shared by the commands that read a config (optimize, simplify, eval, points).
struct ConfigOptions {
  std::string config_path;
  std::vector<std::string> overrides;  // --set key=value
};
void add_config_options(CLI::App& command, ConfigOptions& options, bool required);

}  // namespace motionopt
