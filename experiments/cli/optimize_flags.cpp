#include "experiments/cli/optimize_flags.h"

#include <iostream>

#include "experiments/app/usage_error.h"
#include "experiments/cli/config_request.h"

namespace motionopt {

void add_optimize_flags(CLI::App& command, OptimizeFlags& flags, bool simplified) {
  add_config_options(command, flags.config, /*required=*/true);
  command.add_option("--motion,-m", flags.request.motion_path,
                     "Input motion (.pkl ms or MimicKit, .json); else motions_yaml_path")
      ->check(CLI::ExistingFile);
  command.add_option("--char", flags.request.char_path, "Character MJCF; else char_model")
      ->check(CLI::ExistingFile);
  if (!simplified) {
    command.add_option("--terrain,-t", flags.request.terrain_path,
                       "Terrain: ms .pkl/.json (terrain_data), mesh (.obj .ply .stl .off) or "
                       ".vdb; else terrain.file, else the motion's own terrain")
        ->check(CLI::ExistingFile);
    command.add_option("--constraints", flags.request.constraints_path,
                       "Body constraints JSON (a list per body of {start_frame, end_frame, "
                       "point}); else body_constraints_file, auto_compute_body_constraints or "
                       "the input's misc_data")
        ->check(CLI::ExistingFile);
  }
  command.add_option("--out,-o", flags.request.out_path,
                     "Output motion (.pkl ms, .json; MimicKit with --format mimickit); else "
                     "output_folder_path/<name>_opt.pkl");
  command.add_option("--summary", flags.request.summary_path,
                     "Write a JSON summary: every term before and after, iterations, seconds, "
                     "backend, threads");
  command.add_option("--format", flags.format, "Output format")
      ->check(CLI::IsMember({"auto", "mimickit"}))
      ->capture_default_str();
  command.add_flag("--quiet,-q", flags.quiet, "No progress output");
}

void run_optimize_command(OptimizeFlags& flags, bool simplified) {
  flags.request.config = load_config_with_overrides(flags.config);
  flags.request.simplified = simplified;
  flags.request.format = flags.format == "mimickit" ? OutputFormat::kMimicKit
                                                    : OutputFormat::kByExtension;
  flags.request.progress = !flags.quiet;
  const OptimizeReport report = run_optimize(flags.request);
  if (!flags.quiet) {
    std::cerr << "motionopt: wrote " << report.out_path << " (" << report.iterations
              << " iterations, " << report.seconds << " s, TOTAL " << report.before.total()
              << " -> " << report.after.total() << ")\n";
  }
  if (!report.error.empty()) {
    std::cerr << "motionopt: error: " << report.error << " (the last finite iterate was written)\n";
    throw ExitStatus(kFailureExitCode);
  }
}

}  // namespace motionopt
