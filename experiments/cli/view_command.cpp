// motionopt view --char C --motion M [--compare M2] [--terrain T] [--log FILE] --out
// report.html: a self-contained HTML page (three.js inlined) that plays the motions on the
// terrain with penetration, contacts and the loss curve. Prints the page's path.
#include <iostream>

#include "experiments/app/terrain_input.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/viewer_commands.h"
#include "experiments/cli/viewer_inputs.h"
#include "io/atomic_file.h"
#include "io/export/motion_report.h"
#include "io/export/viewer_page.h"

namespace motionopt {

void add_view_command(CLI::App& app) {
  struct Flags {
    std::string char_path, motion_path, compare_path, terrain_path, log_path, out_path;
    std::string title, backend = "auto";
    bool no_penetration = false, force = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "view",
      "Write a self-contained HTML report that opens offline: the terrain, the motion (and "
      "--compare beside it), play/pause/scrub, per-frame penetration and contacts, the loss "
      "curve of --log");
  command->add_option("--char", flags->char_path, "Character MJCF")->required()->check(CLI::ExistingFile);
  command->add_option("--motion,-m", flags->motion_path, "Motion file (e.g. the input)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--compare", flags->compare_path,
                      "Second motion shown beside it (e.g. the optimized result)")
      ->check(CLI::ExistingFile);
  command->add_option("--terrain", flags->terrain_path,
                      "Terrain file (default: the motion file's own heightfield)")
      ->check(CLI::ExistingFile);
  command->add_option("--log", flags->log_path,
                      "Optimizer log: JSON lines with iteration, TOTAL and the terms")
      ->check(CLI::ExistingFile);
  command->add_option("--out,-o", flags->out_path, "Output HTML")->required();
  command->add_option("--title", flags->title, "Page title (default: the motion file names)");
  command->add_option("--sdf-backend", flags->backend,
                      "SDF for penetration: auto (heightfield, embree for meshes), heightfield, vdb, "
                      "mesh-exact, embree")
      ->capture_default_str();
  command->add_flag("--no-penetration", flags->no_penetration, "Skip the penetration plot");
  command->add_flag("--force", flags->force, "Allow --out to name an input file");
  command->callback([flags]() {
    // Say what is missing before reading anything.
    if (find_viewer_bundle().empty()) throw UsageError("view: " + viewer_bundle_missing_message());
    refuse_overwriting_input(flags->out_path,
                             given_paths({flags->char_path, flags->motion_path, flags->compare_path,
                              flags->terrain_path, flags->log_path}),
                             flags->force);
    const ViewerCommandInputs in = load_viewer_inputs(flags->char_path, flags->motion_path,
                                                      flags->compare_path, flags->terrain_path);
    TerrainSdf sdf;
    if (in.terrain && !flags->no_penetration) {
      TerrainConfig config;
      // Penetration values only: Embree's exact mesh SDF builds in a blink where a vdb grid
      // (auto's choice for meshes) takes seconds.
      config.backend =
          flags->backend == "auto" && !in.terrain->heightfield ? "embree" : flags->backend;
      sdf = make_terrain_sdf(*in.terrain, config);
    }
    MotionReport report;
    report.model = &in.model;
    report.input = &in.motion;
    report.input_label = in.motion_label;
    report.optimized = in.compare ? &*in.compare : nullptr;
    report.optimized_label = in.compare_label;
    report.terrain = in.terrain ? &*in.terrain : nullptr;
    report.sdf = sdf.sdf.get();
    report.loss_log_path = flags->log_path;
    report.title = !flags->title.empty() ? flags->title
                   : in.compare       ? in.motion_label + " vs " + in.compare_label
                                      : in.motion_label;
    std::cout << write_motion_report(flags->out_path, report) << "\n";
  });
}

}  // namespace motionopt
