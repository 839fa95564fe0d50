// motionopt example --out-dir DIR [--seed N]: writes the bundled example (our own data).
#include <iostream>

#include "experiments/app/example_generator.h"
#include "experiments/app/robot_example.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_example_command(CLI::App& app) {
  struct Options {
    std::string out_dir = "example/generated";
    std::uint64_t seed = 1;
    bool robot = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "example",
      "Write the bundled example: character, a perturbed walk onto stairs and under an "
      "overhang, its heightfield and mesh terrains, configs and a batch manifest");
  command->add_option("--out-dir,-o", options->out_dir, "Folder to write into")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "Seed of the perturbation (same seed, same files)")
      ->capture_default_str();
  command->add_flag("--robot", options->robot,
                    "Write the robot example instead: a hinge-joint robot with CAD link meshes "
                    "(STL, visual and collision geoms) and a walk past two joint limits");
  command->callback([options]() {
    const std::vector<std::string> files =
        options->robot ? generate_robot_example(options->out_dir, options->seed).files
                       : generate_example(options->out_dir, options->seed).files;
    for (const std::string& f : files) std::cout << f << "\n";
  });
}

}  // namespace motionopt
