#include "experiments/app/example_terrain_config.h"

#include <sstream>

namespace motionopt {

std::string example_terrain_config(const std::string& name, const std::string& description,
                                   const std::string& terrain_file, const std::string& backend) {
  std::ostringstream yaml;
  yaml << "# motionopt example: " << description << "\n"
       << "# motionopt optimize --config example_" << name
       << ".yaml --motion walk_stairs.pkl --out walk_" << name << "_opt.pkl\n"
       << R"(char_model: humanoid_example.xml
num_iters: 200
step_size: 0.002
auto_compute_body_constraints: true
char_point_samples:
  mesh_num_points: 48
terrain:
)"
       << "  file: " << terrain_file << "\n"
       << "  backend: " << backend << "\n"
       << R"(  voxel_size: 0.03
  exterior_band: 0.5
  interior_band: 0.3
)"
       << "exp_name: example_" << name << "\n"
       << "seed: 1\n";
  return yaml.str();
}

}  // namespace motionopt
