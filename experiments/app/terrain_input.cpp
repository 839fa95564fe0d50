#include "experiments/app/terrain_input.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <utility>

#include "experiments/app/text_file.h"
#include "experiments/app/usage_error.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/primitive_distance.h"
#include "geometry/scene/mjcf_scene.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain_sheet_closure.h"
#include "io/terrain_file.h"

namespace motionopt {
namespace {

// The factory's messages name its own options (SdfOptions); a user knows them by their
// config keys.
const std::pair<const char*, const char*> kConfigKeys[] = {
    {"SdfOptions.vdb_far_field", "terrain.far_field"},
    {"SdfOptions.vdb_far_voxel_size", "terrain.far_voxel_size"},
    {"SdfOptions.vdb_far_exterior_band", "terrain.far_exterior_band"},
    {"SdfOptions.voxel_size", "terrain.voxel_size"},
    {"SdfOptions.exterior_band and interior_band", "terrain.exterior_band and interior_band"}};

std::string config_key_of(const std::string& factory_message) {
  for (const auto& [option, key] : kConfigKeys) {
    if (factory_message.find(option) != std::string::npos)
      return std::string(key).substr(0, std::string(key).find(' '));
  }
  return "terrain.backend";
}

// The message with the option names of the factory replaced by their config keys.
std::string in_config_keys(std::string message) {
  for (const auto& [option, key] : kConfigKeys) {
    const std::string from = option, to = key;
    for (size_t at = message.find(from); at != std::string::npos; at = message.find(from, at))
      message.replace(at, from.size(), to), at += to.size();
  }
  return message;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The terrain_data heightfield of an ms pickle or JSON motion file.
Heightfield heightfield_from_file(const std::string& path) {
  std::optional<Heightfield> heightfield = read_terrain_data(path);
  if (!heightfield)
    throw std::runtime_error(path + ": terrain_data: missing (the file holds no terrain; give "
                             "--terrain or terrain.file)");
  return std::move(*heightfield);
}

}  // namespace

Terrain terrain_from_heightfield(const Heightfield& heightfield, const std::string& source) {
  Terrain terrain;
  terrain.heightfield = heightfield;
  terrain.mesh = heightfield_to_mesh(heightfield, kHeightfieldMeshFloorDepth);
  terrain.mesh.source = source;
  terrain.source = source;
  return terrain;
}

Terrain load_terrain_file(const std::string& path, bool include_visual_geoms) {
  require_readable_file(path, "terrain");
  const std::string ext = lower_extension(path);
  if (ext == ".pkl" || ext == ".json")
    return terrain_from_heightfield(heightfield_from_file(path), path);
  if (ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off") {
    Terrain terrain;
    MeshLoadNotes notes;
    terrain.mesh = load_mesh(path, &notes);
    terrain.source = path;
    // Every face is kept; what is odd about them is said once (open edges alone are a
    // terrain sheet's rim: nothing to say).
    const MeshReport topology = check_mesh_by_position(terrain.mesh);
    if (!notes.faces.clean() || topology.non_manifold_edges > 0)
      std::cerr << "motionopt: note: terrain " << path << ": every face is kept ("
                << notes.faces.duplicate << " repeated, " << notes.faces.degenerate
                << " of zero area, " << topology.non_manifold_edges
                << " edges shared by more than two faces, " << topology.boundary_edges
                << " open edges); the mesh backends read it by winding number (how: the sdf "
                   "command's terrain_report)\n";
    return terrain;
  }
  if (ext == ".xml") {
    SceneOptions options;
    options.include_visual_geoms = include_visual_geoms;
    Scene scene = read_mjcf_scene(path, options);
    if (!scene.ignored.empty()) std::cerr << "motionopt: note: terrain: " << path << ": " << scene.ignored << "\n";
    try {
      return terrain_from_solids(std::move(scene.solids), path);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  if (ext == ".vdb") {
    Terrain terrain;
    terrain.grid_file = path;
    terrain.source = path;
    return terrain;
  }
  throw UsageError("terrain: " + path +
                   ": unknown extension (expected .pkl, .json, .obj, .ply, .stl, .off, .xml or .vdb)");
}

std::optional<Terrain> clip_terrain(const std::string& terrain_path,
                                    const std::optional<Heightfield>& motion_terrain,
                                    const std::string& motion_path, bool include_visual_geoms) {
  if (!terrain_path.empty()) return load_terrain_file(terrain_path, include_visual_geoms);
  if (motion_terrain)
    return terrain_from_heightfield(*motion_terrain, motion_path + " (terrain_data)");
  return std::nullopt;
}

Terrain require_clip_terrain(const std::string& terrain_path,
                             const std::optional<Heightfield>& motion_terrain,
                             const std::string& motion_path, bool include_visual_geoms) {
  std::optional<Terrain> terrain =
      clip_terrain(terrain_path, motion_terrain, motion_path, include_visual_geoms);
  if (!terrain)
    throw UsageError("terrain: " + motion_path +
                     " holds no terrain_data; give --terrain (or terrain.file in a config)");
  return std::move(*terrain);
}

std::string terrain_path_of(const std::string& flag_path, const Config& config) {
  if (!flag_path.empty() || config.terrain.file.empty()) return flag_path;
  return resolve_input_path(config.terrain.file, config);
}

void require_terrain_mesh(const Terrain& terrain, const std::string& what) {
  if (terrain.grid_file.empty()) return;
  throw UsageError("terrain: " + terrain.grid_file + ": a .vdb grid has no mesh, and " + what +
                   " needs one; give the mesh or ms file the grid was built from");
}

TerrainSdf make_terrain_sdf(const Terrain& terrain, const TerrainConfig& config) {
  auto is_open_mesh = [&terrain] {
    return !terrain.heightfield && !terrain.mesh.triangles.empty() &&
           check_mesh(terrain.mesh).boundary_edges > 0;
  };
  SdfOptions options;
  options.backend = config.backend;
  // A grid terrain: only vdb reads it (the factory names other backends as an error).
  if (options.backend == "auto") {
    const bool analytic = !terrain.solids.empty() &&
                          std::all_of(terrain.solids.begin(), terrain.solids.end(),
                                      [](const Solid& s) { return is_analytic(s.type); });
    options.backend = terrain.heightfield ? "heightfield" : analytic ? "primitives" : "vdb";
    // vdb signs its grid by flood fill, which an open rim lets through; embree signs any mesh
    // by winding number, so an open mesh left open gets embree rather than vdb's refusal.
    if (options.backend == "vdb" && !config.close_open_mesh && is_open_mesh())
      options.backend = "embree";
  }
  options.voxel_size = config.voxel_size;
  options.exterior_band = config.exterior_band;
  options.interior_band = config.interior_band;
  options.vdb_far_field = config.far_field;
  options.vdb_far_voxel_size = config.far_voxel_size;
  options.vdb_far_exterior_band = config.far_exterior_band;
  options.cache_dir = config.cache_dir;
  const bool close_sheet = config.close_open_mesh && is_open_mesh();
  TerrainSdf out;
  try {
    if (close_sheet) {
      Terrain closed = terrain;
      closed.mesh = close_terrain_sheet(terrain.mesh, kOpenSheetFloorDepth);
      out.sdf = make_signed_distance(closed, options);
    } else {
      out.sdf = make_signed_distance(terrain, options);
    }
  } catch (const std::invalid_argument& e) {
    if (close_sheet) throw UsageError("terrain.close_open_mesh: " + in_config_keys(e.what()));
    const bool hint = !config.close_open_mesh && is_open_mesh();
    throw UsageError(config_key_of(e.what()) + ": " + in_config_keys(e.what()) +
                     (hint ? " (an open terrain sheet with one rim can be closed: "
                             "terrain.close_open_mesh: true, or sdf --close-open-mesh)"
                           : ""));
  }
  out.backend = out.sdf->name();
  return out;
}

}  // namespace motionopt
