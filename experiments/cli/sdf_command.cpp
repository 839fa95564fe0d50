// motionopt sdf --terrain T [--backend B] [--voxel-size H] --points Q.json --out D.json
#include <nlohmann/json.hpp>

#include "experiments/app/terrain_input.h"
#include "experiments/app/text_file.h"
#include "experiments/app/usage_error.h"
#include "experiments/cli/commands.h"
#include "io/atomic_file.h"

namespace motionopt {
namespace {

// A list of [x, y, z], or {"points": [...]}.
std::vector<Eigen::Vector3d> read_query_points(const std::string& path) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(read_text_file(path, "points"));
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": bad JSON: " + e.what());
  }
  const nlohmann::json& list = root.is_object() && root.contains("points") ? root["points"] : root;
  if (!list.is_array()) throw UsageError("points: " + path + ": expected a list of [x, y, z]");
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& p = list[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      throw UsageError("points: " + path + ": entry " + std::to_string(i) +
                       ": expected [x, y, z] numbers");
    points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return points;
}

}  // namespace

void add_sdf_command(CLI::App& app) {
  struct Flags {
    std::string terrain_path, points_path, out_path;
    TerrainConfig terrain;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* command = app.add_subcommand(
      "sdf", "Signed distance to the terrain (negative inside) and its gradient at points: "
             "{\"value\": [...], \"gradient\": [[x, y, z], ...]}");
  command->add_option("--terrain,-t", flags->terrain_path,
                      "Terrain: ms .pkl/.json, mesh (.obj .ply .stl .off), MJCF scene (.xml) or .vdb")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--backend", flags->terrain.backend,
                      "auto, heightfield, vdb, mesh-exact, embree or primitives")
      ->check(CLI::IsMember({"auto", "heightfield", "vdb", "mesh-exact", "embree", "primitives"}))
      ->capture_default_str();
  command->add_option("--voxel-size", flags->terrain.voxel_size,
                      "vdb voxel size (metres; a .vdb terrain keeps its own)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_flag("--close-open-mesh", flags->terrain.close_open_mesh,
                    "Close an open terrain sheet (one rim) with walls and a floor first");
  command->add_option("--points", flags->points_path, "JSON list of [x, y, z]")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out,-o", flags->out_path, "Output JSON")->required();
  command->callback([flags]() {
    const std::vector<Eigen::Vector3d> points = read_query_points(flags->points_path);
    const Terrain terrain =
        load_terrain_file(flags->terrain_path, flags->terrain.include_visual_geoms);
    const TerrainSdf sdf = make_terrain_sdf(terrain, flags->terrain);
    std::vector<double> values(points.size());
    std::vector<Eigen::Vector3d> gradients(points.size());
    sdf.sdf->query(points.data(), points.size(), values.data(), gradients.data());
    nlohmann::json gradient = nlohmann::json::array();
    for (const auto& g : gradients) gradient.push_back({g.x(), g.y(), g.z()});
    nlohmann::json out = {{"backend", sdf.backend}, {"value", values}, {"gradient", gradient}};
    // How a mesh terrain was read (open parts, flipped or overlapping components).
    if (!sdf.sdf->report().empty()) out["terrain_report"] = sdf.sdf->report();
    refuse_overwriting_input(flags->out_path, {flags->terrain_path, flags->points_path}, false);
    write_file_atomically(flags->out_path, out.dump() + "\n");
  });
}

}  // namespace motionopt
