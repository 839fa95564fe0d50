// motionopt constraints --char C --motion M [--terrain T] [--projection closest|parc]
// --out BC.json: PARC's approximate body constraints from the motion's contact labels.
#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/app/terrain_input.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"
#include "io/json_motion_file.h"
#include "optim/approx_body_constraints.h"

namespace motionopt {

void add_constraints_command(CLI::App& app) {
  struct Flags {
    std::string char_path, motion_path, terrain_path, out_path;
    std::string projection = "closest";
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "constraints",
      "Approximate body constraints (hands and feet in contact, projected onto the terrain) "
      "as JSON: a list per body of {start_frame, end_frame, point}");
  command->add_option("--char", flags->char_path, "Character MJCF")->required()->check(CLI::ExistingFile);
  command->add_option("--motion,-m", flags->motion_path, "Motion with contact labels")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--terrain,-t", flags->terrain_path, "Terrain; else the motion's own")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--projection", flags->projection,
                   "closest: the exact closest surface point (default); parc: PARC's SGD on "
                   "the heightfield columns, to reproduce PARC's points")
      ->check(CLI::IsMember({"closest", "parc"}));
  command->add_option("--out,-o", flags->out_path, "Output JSON")->required();
  command->callback([flags]() {
    const Model model = load_character_model(flags->char_path);
    const MotionFile motion = load_motion(flags->motion_path, model);
    const Terrain terrain =
        require_clip_terrain(flags->terrain_path, motion.terrain, flags->motion_path);
    require_terrain_mesh(terrain, "constraints (projecting contacts onto it)");
    if (motion.motion.contacts.empty())
      throw UsageError("motion: " + flags->motion_path + " has no contact labels");
    WriteOptions options;
    options.inputs = {flags->char_path, flags->motion_path};
    if (!flags->terrain_path.empty()) options.inputs.push_back(flags->terrain_path);
    write_body_constraints_json(flags->out_path,
                                compute_approx_body_constraints(
                                    motion.motion, model, terrain,
                                    constraint_options_for(flags->projection, "--projection")),
                                options);
  });
}

}  // namespace motionopt
