// Writes the report page the browser test opens: PARC's teaser input beside PARC's
// optimized result on the teaser terrain, with penetration from the exact heightfield SDF
// and a loss curve; and the same scene as glTF for the glTF validator.
// Usage: motionopt_viewer_fixture OUT.html EXPECTED.json [OUT.glb]
// EXPECTED.json gets what the page must show: {"frames", "bodies", "motions"}.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "geometry/heightfield_sdf.h"
#include "io/export/gltf_export.h"
#include "io/export/viewer_page.h"
#include "teaser_data.h"

int main(int argc, char** argv) {
  using namespace motionopt;
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: motionopt_viewer_fixture OUT.html EXPECTED.json [OUT.glb]\n";
    return 2;
  }
  try {
    const Model model = testing::humanoid();
    const MotionFrames input = testing::teaser_motion("input");
    const MotionFrames optimized = testing::teaser_motion("parc_opt");
    Terrain terrain;
    terrain.heightfield = testing::teaser_heightfield();
    terrain.mesh = testing::teaser_terrain_mesh();
    const HeightfieldSignedDistance sdf(*terrain.heightfield);
    // A loss curve shaped like an optimizer's (the page only plots it).
    LossLog loss;
    loss.terms = {"TOTAL", "penetration", "contact"};
    loss.values.resize(3);
    for (int i = 0; i <= 100; i += 5) {
      loss.iterations.push_back(i);
      loss.values[0].push_back(50.0 * std::exp(-0.04 * i) + 1.0);
      loss.values[1].push_back(30.0 * std::exp(-0.06 * i) + 0.1);
      loss.values[2].push_back(5.0 * std::exp(-0.02 * i) + 0.5);
    }
    ViewerInputs inputs;
    inputs.model = &model;
    inputs.motions = {{"input", &input, ""}, {"PARC optimized", &optimized, ""}};
    inputs.terrain = &terrain;
    inputs.sdf = &sdf;
    inputs.loss = &loss;
    inputs.title = "teaser: input vs PARC optimized";
    std::cout << write_viewer_page(argv[1], inputs) << "\n";
    std::ofstream(argv[2]) << "{\"frames\": " << std::max(input.num_frames(), optimized.num_frames())
                           << ", \"bodies\": " << model.num_bodies()
                           << ", \"motions\": " << inputs.motions.size() << "}\n";
    if (argc == 4) {
      write_gltf_file(argv[3], model,
                      {{"input", &input, default_character_color(0)},
                       {"parc_opt", &optimized, default_character_color(1)}},
                      &terrain, GltfExportOptions{});
    }
  } catch (const std::exception& e) {
    std::cerr << "motionopt_viewer_fixture: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
