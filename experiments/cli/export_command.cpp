// motionopt export --char C --motion M [--terrain T] [--compare M2] --out X.glb | X.bvh:
// glTF 2.0 binary (bodies, terrain, contact markers, a tinted second character) or BVH.
#include <filesystem>
#include <iostream>

#include "experiments/app/usage_error.h"
#include "experiments/cli/viewer_commands.h"
#include "experiments/cli/viewer_inputs.h"
#include "io/atomic_file.h"
#include "io/export/bvh_export.h"
#include "io/export/gltf_export.h"

namespace motionopt {

void add_export_command(CLI::App& app) {
  struct Flags {
    std::string char_path, motion_path, compare_path, terrain_path, out_path;
    std::string format = "auto", bvh_axes = "y-up";
    double bvh_scale = 1.0;
    int segments = 24;
    double contact_threshold = 0.5;
    bool force = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "export",
      "Export a motion for Blender and web viewers: glTF binary (.glb: one node per body, the "
      "terrain, contact markers, --compare as a second tinted character) or BVH (.bvh)");
  command->add_option("--char", flags->char_path, "Character MJCF")->required()->check(CLI::ExistingFile);
  command->add_option("--motion,-m", flags->motion_path, "Motion file")->required()->check(CLI::ExistingFile);
  command->add_option("--compare", flags->compare_path,
                      "Second motion shown beside the first (e.g. the optimized result); glTF only")
      ->check(CLI::ExistingFile);
  command->add_option("--terrain", flags->terrain_path,
                      "Terrain file (default: the motion file's own heightfield); glTF only")
      ->check(CLI::ExistingFile);
  command->add_option("--out,-o", flags->out_path, "Output .glb or .bvh")->required();
  command->add_option("--format", flags->format, "auto (by extension), gltf or bvh")
      ->check(CLI::IsMember({"auto", "gltf", "bvh"}))
      ->capture_default_str();
  command->add_option("--bvh-axes", flags->bvh_axes,
                      "BVH world axes: y-up (x, z, -y; most tools) or z-up (as motionopt)")
      ->check(CLI::IsMember({"y-up", "z-up"}))
      ->capture_default_str();
  command->add_option("--bvh-scale", flags->bvh_scale, "BVH length unit per metre (100: cm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--segments", flags->segments, "glTF: subdivisions of round geoms")
      ->check(CLI::Range(3, 256))
      ->capture_default_str();
  command->add_option("--contact-threshold", flags->contact_threshold,
                      "glTF: a contact label at or above this shows the marker")
      ->capture_default_str();
  command->add_flag("--force", flags->force, "Allow --out to name an input file");
  command->callback([flags]() {
    std::string format = flags->format;
    if (format == "auto") {
      const std::string ext = std::filesystem::path(flags->out_path).extension().string();
      if (ext == ".glb") {
        format = "gltf";
      } else if (ext == ".bvh") {
        format = "bvh";
      } else {
        throw UsageError("export: --out " + flags->out_path +
                         ": cannot tell the format from the extension (use .glb or .bvh, or "
                         "--format gltf|bvh)");
      }
    }
    if (format == "bvh" && !flags->compare_path.empty()) {
      throw UsageError("export: BVH holds one motion; --compare needs --out X.glb");
    }
    refuse_overwriting_input(flags->out_path,
                             given_paths({flags->char_path, flags->motion_path, flags->compare_path,
                              flags->terrain_path}),
                             flags->force);
    const ViewerCommandInputs in =
        load_viewer_inputs(flags->char_path, flags->motion_path, flags->compare_path,
                           format == "gltf" ? flags->terrain_path : "");
    if (format == "bvh") {
      BvhExportOptions options;
      options.axes = flags->bvh_axes == "z-up" ? BvhAxes::kZUp : BvhAxes::kYUp;
      options.scale = flags->bvh_scale;
      write_bvh_file(flags->out_path, in.model, in.motion, options);
    } else {
      std::vector<GltfCharacter> characters = {
          {in.motion_label, &in.motion, default_character_color(0)}};
      if (in.compare) characters.push_back({in.compare_label, &*in.compare, default_character_color(1)});
      GltfExportOptions options;
      options.segments = flags->segments;
      options.contact_threshold = flags->contact_threshold;
      write_gltf_file(flags->out_path, in.model, characters, in.terrain ? &*in.terrain : nullptr,
                      options);
    }
    std::cout << std::filesystem::absolute(flags->out_path).lexically_normal().string() << "\n";
  });
}

}  // namespace motionopt
