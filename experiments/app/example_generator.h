// `motionopt example`: writes the bundled example into a folder, all of it generated here:
//   humanoid_example.xml, meshes/head.obj   the example character (from example/)
//   walk_stairs.pkl                         the perturbed walk on the stairs heightfield (ms)
//   walk_stairs_clean.pkl                   the same walk before perturbation (for reference)
//   overhang_terrain.obj                    ground, stairs, platform and the roof slab (mesh)
//   example.yaml                            config for the heightfield run (quick start)
//   example_overhang.yaml                   config for the mesh terrain run (vdb backend)
//   scene_terrain.xml, example_scene.yaml   an MJCF scene terrain and its config (primitives)
//   clips/walk_seed{1,2,3}.pkl, manifest.yaml  three perturbed variants for `motionopt batch`
// Deterministic for the seed: the same seed gives the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motionopt {

struct ExampleOutputs {
  std::string folder;
  std::string character, motion, clean_motion, mesh_terrain, config, overhang_config, manifest;
  std::string scene_terrain, scene_config;
  std::vector<std::string> files;  // everything written
};

ExampleOutputs generate_example(const std::string& folder, std::uint64_t seed);

}  // namespace motionopt
