// motionopt eval --char C --motion M [--source S] [--terrain T] [--config CFG]
//                [--body-points P.json] [--constraints BC.json] [--grad G.json]
#include <iomanip>
#include <iostream>

#include "experiments/app/eval_job.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/config_request.h"

namespace motionopt {

void add_eval_command(CLI::App& app) {
  struct Flags {
    ConfigOptions config;
    EvalRequest request;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "eval",
      "Print every loss term (PARC's _LOSS names) and TOTAL of a motion against a source, "
      "as one JSON object");
  add_config_options(*command, flags->config, /*required=*/false);
  command->add_option("--char", flags->request.char_path, "Character MJCF; else char_model")
      ->check(CLI::ExistingFile);
  command->add_option("--motion,-m", flags->request.target_path, "The motion evaluated (target)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--source,-s", flags->request.source_path,
                      "The source motion (default: the target itself)")
      ->check(CLI::ExistingFile);
  command->add_option("--terrain,-t", flags->request.terrain_path,
                      "Terrain file; else terrain.file, else the source's terrain_data")
      ->check(CLI::ExistingFile);
  command->add_option("--body-points", flags->request.body_points_path,
                      "Body sample points JSON (a list per body of [x, y, z])")
      ->check(CLI::ExistingFile);
  command->add_option("--constraints", flags->request.constraints_path, "Body constraints JSON")
      ->check(CLI::ExistingFile);
  command->add_option("--grad", flags->request.grad_path,
                      "Write the gradient of TOTAL: {root_pos, root_rot_expmap, joint_dof}");
  command->callback([flags]() {
    flags->request.config = load_config_with_overrides(flags->config);
    const nlohmann::json losses = run_eval(flags->request);
    std::cout << std::setprecision(17) << losses.dump() << "\n";
  });
}

}  // namespace motionopt
