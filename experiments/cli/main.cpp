// motionopt: makes character motion physically plausible on terrain (see --help).
#include <iostream>
#include <string>

#include "experiments/app/huge_page_heap.h"
#include "experiments/app/nearest_key.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/config_request.h"
#include "experiments/cli/viewer_commands.h"

namespace motionopt {

void add_config_options(CLI::App& command, ConfigOptions& options, bool required) {
  CLI::Option* config = command.add_option("--config,-c", options.config_path,
                                           "YAML config (PARC's motion_opt.yaml keys and ours)");
  config->check(CLI::ExistingFile);
  if (required) config->required();
  command.add_option("--set", options.overrides,
                     "Override a config key, e.g. --set num_iters=50 --set terrain.backend=vdb")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

Config load_config_with_overrides(const ConfigOptions& options) {
  Config config = options.config_path.empty() ? Config() : load_config(options.config_path);
  for (const std::string& assignment : options.overrides) apply_config_override(assignment, config);
  for (const std::string& note : config.notes) std::cerr << "motionopt: note: " << note << "\n";
  return config;
}

}  // namespace motionopt

namespace {

// An unknown first word is almost always a typo of a subcommand: say which.
bool reject_unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (const std::string& name : names)
    if (name == word) return false;
  std::string message = "motionopt: unknown command '" + word + "'";
  const std::string hint = motionopt::nearest_key(word, names);
  if (!hint.empty()) message += "; did you mean '" + hint + "'?";
  std::cerr << message << " (see motionopt --help)\n";
  return true;
}

// Messages from deep inside a library may span lines; stderr gets one.
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at))
    text.replace(at, 1, "; ");
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  // Only a speed-up: when the kernel or the C library says no, memory works as before.
  motionopt::reserve_huge_page_heap(std::size_t{512} << 20);
  CLI::App app{
      "motionopt: makes character motion physically plausible on terrain (PARC's motion "
      "optimizer in C++).",
      "motionopt"};
  app.set_version_flag("--version", "motionopt " MOTIONOPT_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  motionopt::add_optimize_command(app);
  motionopt::add_eval_command(app);
  motionopt::add_fk_command(app);
  motionopt::add_constraints_command(app);
  motionopt::add_points_command(app);
  motionopt::add_sdf_command(app);
  motionopt::add_simplify_command(app);
  motionopt::add_convert_command(app);
  motionopt::add_batch_command(app);
  motionopt::add_example_command(app);
  motionopt::add_export_command(app);
  motionopt::add_view_command(app);

  if (reject_unknown_command(app, argc, argv)) return motionopt::kUsageExitCode;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line: which command, what is wrong, where to look.
    std::string command = "motionopt";
    for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
    std::cerr << command << ": " << e.what() << " (see " << command << " --help)\n";
    return motionopt::kUsageExitCode;
  } catch (const motionopt::ExitStatus& e) {
    return e.code();
  } catch (const motionopt::UsageError& e) {
    std::cerr << "motionopt: " << one_line(e.what()) << "\n";
    return motionopt::kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << "motionopt: error: " << one_line(e.what()) << "\n";
    return motionopt::kFailureExitCode;
  }
  return 0;
}
