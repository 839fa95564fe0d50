// motionopt points --char C [--config CFG] --out P.json: the body-local sample points.
#include "experiments/app/character_input.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/config_request.h"
#include "io/json_motion_file.h"

namespace motionopt {

void add_points_command(CLI::App& app) {
  struct Flags {
    ConfigOptions config;
    std::string char_path, out_path;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "points",
      "Body sample points (char_point_samples of the config) as JSON: a list per body of "
      "body-local [x, y, z]");
  add_config_options(*command, flags->config, /*required=*/false);
  command->add_option("--char", flags->char_path, "Character MJCF")->required()->check(CLI::ExistingFile);
  command->add_option("--out,-o", flags->out_path, "Output JSON")->required();
  command->callback([flags]() {
    const Config config = load_config_with_overrides(flags->config);
    const Model model = load_character_model(flags->char_path);
    WriteOptions options;
    options.inputs = {flags->char_path};
    if (!flags->config.config_path.empty()) options.inputs.push_back(flags->config.config_path);
    write_body_points_json(flags->out_path, character_body_points(model, config), options);
  });
}

}  // namespace motionopt
