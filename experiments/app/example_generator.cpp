#include "experiments/app/example_generator.h"

#include <filesystem>

#include "experiments/app/example_assets.h"
#include "experiments/app/example_scene.h"
#include "experiments/app/example_scene_terrain.h"
#include "experiments/app/example_terrain_config.h"
#include "geometry/mesh_io.h"
#include "io/atomic_file.h"
#include "io/motion_file.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt {
namespace {
namespace fs = std::filesystem;

// Iterations and weights chosen so the quick start optimizes in seconds on two cores.
const char* kExampleConfig = R"(# motionopt example: the perturbed stairs walk on its heightfield.
# motionopt optimize --config example.yaml --motion walk_stairs.pkl --out walk_stairs_opt.pkl
char_model: humanoid_example.xml
num_iters: 200
step_size: 0.002
w_root_pos: 1.0
w_root_rot: 10.0
w_joint_rot: 1.0
w_smoothness: 10.0
w_penetration: 100.0
w_contact: 100.0
w_sliding: 1000.0
w_body_constraints: 500.0
# JERK at 80 (PARC's default is 1): beside w_plant the planted feet's lift-offs are smoothed
# within the 200 iterations (plant's JERK 2.13 at w_jerk 1, 0.0004 at 80; parc's 0.12, 0.017).
w_jerk: 80.0
max_jerk: 1000.0
# Feet held still while labelled in contact (PARC's own model, which keeps the input's
# skating: contact_model: parc); flickering labels steadied first.
contact_model: plant
plant_target: anchor
w_plant: 30000.0
plant_blend_frames: 2
contact_gap_fill: 1
min_contact_run: 2
frame_stride: 1
auto_compute_body_constraints: true
char_point_samples:
  sphere_num_subdivisions: 0
  box_num_slices: 2
  box_dim_x: 3
  box_dim_y: 6
  capsule_num_circle_points: 4
  capsule_num_sphere_subdivisions: 0
  capsule_num_cylinder_slices: 4
  mesh_num_points: 48
terrain:
  backend: heightfield
exp_name: example
seed: 1
)";

}  // namespace

ExampleOutputs generate_example(const std::string& folder, std::uint64_t seed) {
  ExampleOutputs out;
  out.folder = folder;
  const fs::path dir(folder);
  fs::create_directories(dir / "meshes");
  fs::create_directories(dir / "clips");
  auto path = [&](const std::string& name) {
    const std::string p = (dir / name).string();
    out.files.push_back(p);
    return p;
  };

  out.character = path("humanoid_example.xml");
  write_file_atomically(out.character, example_mjcf_text());
  write_file_atomically(path("meshes/head.obj"), example_head_mesh_text());
  const Model model = load_mjcf(out.character);

  const Heightfield ground = example_heightfield();
  auto write_walk = [&](const std::string& file, std::uint64_t walk_seed, bool perturb) {
    MotionFile motion_file;
    motion_file.motion = example_walk_motion(model, {walk_seed, perturb});
    motion_file.terrain = ground;
    write_motion_file(file, motion_file, model, MotionFileFormat::kParcMs);
  };
  out.motion = path("walk_stairs.pkl");
  write_walk(out.motion, seed, true);
  out.clean_motion = path("walk_stairs_clean.pkl");
  write_walk(out.clean_motion, seed, false);

  out.mesh_terrain = path("overhang_terrain.obj");
  save_mesh(example_overhang_mesh(ground), out.mesh_terrain);

  out.config = path("example.yaml");
  write_file_atomically(out.config, kExampleConfig);
  out.overhang_config = path("example_overhang.yaml");
  write_file_atomically(out.overhang_config,
                        example_terrain_config("overhang",
                                               "the same walk on the mesh terrain, whose roof\n"
                                               "# slab over the platform makes the character duck "
                                               "(a heightfield cannot hold it).",
                                               "overhang_terrain.obj", "vdb"));

  out.scene_terrain = path("scene_terrain.xml");
  write_file_atomically(out.scene_terrain, example_scene_terrain_xml());
  out.scene_config = path("example_scene.yaml");
  write_file_atomically(out.scene_config, example_scene_config());

  std::string manifest = "# Three perturbed variants of the walk: motionopt batch --manifest manifest.yaml\nmotions:\n";
  for (std::uint64_t k = 1; k <= 3; ++k) {
    const std::string name = "clips/walk_seed" + std::to_string(seed * 10 + k) + ".pkl";
    write_walk(path(name), seed * 10 + k, true);
    manifest += "  - {file: " + name + ", weight: 1.0}\n";
  }
  out.manifest = path("manifest.yaml");
  write_file_atomically(out.manifest, manifest);
  return out;
}

}  // namespace motionopt
