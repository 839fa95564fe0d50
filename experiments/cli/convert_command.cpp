// motionopt convert IN OUT --char C [--format mimickit]: between PARC ms .pkl, JSON and
// MimicKit (the character gives the dof layout).
#include <filesystem>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"

namespace motionopt {

void add_convert_command(CLI::App& app) {
  struct Flags {
    std::string in_path, out_path, char_path, format = "auto";
    bool force = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "convert", "Convert a motion between PARC ms .pkl, JSON and MimicKit .pkl");
  command->add_option("in", flags->in_path, "Input motion")->required()->check(CLI::ExistingFile);
  command->add_option("out", flags->out_path, "Output motion (.pkl ms, .json)")->required();
  command->add_option("--char", flags->char_path,
                      "Character MJCF (needed for the dof layout of every format)")
      ->check(CLI::ExistingFile);
  command->add_option("--format", flags->format,
                      "Output format: auto (ms for .pkl, JSON for .json) or mimickit")
      ->check(CLI::IsMember({"auto", "ms", "json", "mimickit"}))
      ->capture_default_str();
  command->callback([flags]() {
    if (flags->char_path.empty())
      throw UsageError("convert: --char is needed (motion files store joint rotations or dofs "
                       "whose layout comes from the character)");
    const Model model = load_character_model(flags->char_path);
    const MotionFile motion = load_motion(flags->in_path, model);
    MotionFileFormat format = MotionFileFormat::kAuto;
    if (flags->format == "mimickit") format = MotionFileFormat::kMimicKit;
    if (flags->format == "ms") format = MotionFileFormat::kParcMs;
    if (flags->format == "json") format = MotionFileFormat::kJson;
    if (format == MotionFileFormat::kAuto) {
      const std::string ext = std::filesystem::path(flags->out_path).extension().string();
      if (ext == ".json") format = MotionFileFormat::kJson;
      else if (ext == ".pkl") format = MotionFileFormat::kParcMs;
      else throw UsageError("convert: " + flags->out_path + ": unknown extension (expected .pkl or .json)");
    }
    WriteOptions options;
    options.inputs = {flags->in_path, flags->char_path};
    write_motion_file(flags->out_path, motion, model, format, options);
  });
}

}  // namespace motionopt
