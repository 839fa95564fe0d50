// motionopt fk --char C --motion M --out FK.json: world body positions and rotations.
#include <nlohmann/json.hpp>

#include "experiments/app/character_input.h"
#include "experiments/app/clip_input.h"
#include "experiments/cli/commands.h"
#include "io/atomic_file.h"
#include "kinematics/forward_kinematics.h"

namespace motionopt {

void add_fk_command(CLI::App& app) {
  struct Flags {
    std::string char_path, motion_path, out_path;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "fk", "Forward kinematics: body_pos [T][B][3] and body_rot [T][B][4] (x, y, z, w) as JSON");
  command->add_option("--char", flags->char_path, "Character MJCF")->required()->check(CLI::ExistingFile);
  command->add_option("--motion,-m", flags->motion_path, "Motion file")->required()->check(CLI::ExistingFile);
  command->add_option("--out,-o", flags->out_path, "Output JSON")->required();
  command->callback([flags]() {
    const Model model = load_character_model(flags->char_path);
    const MotionFile motion = load_motion(flags->motion_path, model);
    refuse_overwriting_input(flags->out_path, {flags->char_path, flags->motion_path}, false);
    BodyStates states;
    forward_kinematics(model, motion.motion, states);
    nlohmann::json names = nlohmann::json::array(), pos = nlohmann::json::array(),
                   rot = nlohmann::json::array();
    for (int b = 0; b < model.num_bodies(); ++b) names.push_back(model.body(b).name);
    for (int t = 0; t < states.num_frames; ++t) {
      nlohmann::json frame_pos = nlohmann::json::array(), frame_rot = nlohmann::json::array();
      for (int b = 0; b < states.num_bodies; ++b) {
        const Vec3& p = states.position(t, b);
        const Quat& q = states.rotation(t, b);
        frame_pos.push_back({p.x(), p.y(), p.z()});
        frame_rot.push_back({q.x(), q.y(), q.z(), q.w()});
      }
      pos.push_back(frame_pos);
      rot.push_back(frame_rot);
    }
    const nlohmann::json out = {{"body_names", names}, {"body_pos", pos}, {"body_rot", rot}};
    write_file_atomically(flags->out_path, out.dump() + "\n");
  });
}

}  // namespace motionopt
