#include "experiments/app/terrain_input.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "experiments/app/text_file.h"
#include "experiments/app/usage_error.h"
#include "geometry/heightfield_mesh.h"
#include "geometry/mesh_io.h"
#include "geometry/sdf_factory.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"

namespace motionopt {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

[[noreturn]] void no_terrain(const std::string& path) {
  throw std::runtime_error(path + ": terrain_data: missing (the file holds no terrain; give "
                           "--terrain or terrain.file)");
}

// terrain_data of an ms pickle: {hf [nx, ny], min_point [2], dx, hf_maxmin [nx, ny, 2]}.
Heightfield heightfield_from_pickle(const std::string& path) {
  const PickleValue sections = parc_sections_from_ms_bytes(read_file_bytes(path), path);
  const PickleValue* t = sections.find("terrain_data");
  if (!t || t->is_none()) no_terrain(path);
  auto array = [&](const char* key) -> const NdArray& {
    const PickleValue* v = t->find(key);
    if (!v || !v->is(PickleKind::kArray))
      throw std::runtime_error(path + ": terrain_data." + key + ": expected a numpy array");
    return v->as_array();
  };
  Heightfield hf;
  const NdArray& h = array("hf");
  if (h.ndim() != 2) throw std::runtime_error(path + ": terrain_data.hf: expected shape [nx, ny]");
  hf.nx = static_cast<int>(h.shape[0]);
  hf.ny = static_cast<int>(h.shape[1]);
  hf.heights = h.to_doubles();
  const std::vector<double> mp = array("min_point").to_doubles();
  if (mp.size() != 2) throw std::runtime_error(path + ": terrain_data.min_point: expected [x, y]");
  hf.min_point = Eigen::Vector2d(mp[0], mp[1]);
  const PickleValue* dx = t->find("dx");
  if (!dx) throw std::runtime_error(path + ": terrain_data.dx: missing");
  hf.dx = dx->is(PickleKind::kArray) ? dx->as_array().element(0) : dx->as_number();
  hf.validate((path + ": terrain_data").c_str());
  return hf;
}

Heightfield heightfield_from_json(const std::string& path) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(read_text_file(path, "terrain"));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": bad JSON: " + e.what());
  }
  if (!root.contains("terrain_data") || root["terrain_data"].is_null()) no_terrain(path);
  const nlohmann::json& t = root["terrain_data"];
  try {
    Heightfield hf;
    const auto& rows = t.at("hf");
    hf.nx = static_cast<int>(rows.size());
    hf.ny = hf.nx > 0 ? static_cast<int>(rows[0].size()) : 0;
    for (const auto& row : rows) {
      if (static_cast<int>(row.size()) != hf.ny)
        throw std::runtime_error(path + ": terrain_data.hf: rows of different lengths");
      for (const auto& v : row) hf.heights.push_back(v.get<double>());
    }
    hf.min_point = Eigen::Vector2d(t.at("min_point").at(0).get<double>(),
                                   t.at("min_point").at(1).get<double>());
    hf.dx = t.at("dx").get<double>();
    hf.validate((path + ": terrain_data").c_str());
    return hf;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": terrain_data: " + e.what());
  }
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

Terrain load_terrain_file(const std::string& path) {
  require_readable_file(path, "terrain");
  const std::string ext = lower_extension(path);
  if (ext == ".pkl") return terrain_from_heightfield(heightfield_from_pickle(path), path);
  if (ext == ".json") return terrain_from_heightfield(heightfield_from_json(path), path);
  if (ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off") {
    Terrain terrain;
    terrain.mesh = load_mesh(path);
    terrain.source = path;
    return terrain;
  }
  if (ext == ".vdb") {
    Terrain terrain;
    terrain.grid_file = path;
    terrain.source = path;
    return terrain;
  }
  throw UsageError("terrain: " + path +
                   ": unknown extension (expected .pkl, .json, .obj, .ply, .stl, .off or .vdb)");
}

void require_terrain_mesh(const Terrain& terrain, const std::string& what) {
  if (terrain.grid_file.empty()) return;
  throw UsageError("terrain: " + terrain.grid_file + ": a .vdb grid has no mesh, and " + what +
                   " needs one; give the mesh or ms file the grid was built from");
}

TerrainSdf make_terrain_sdf(const Terrain& terrain, const TerrainConfig& config) {
  SdfOptions options;
  options.backend = config.backend;
  // A grid terrain: only vdb reads it (the factory names other backends as an error).
  if (options.backend == "auto") options.backend = terrain.heightfield ? "heightfield" : "vdb";
  options.voxel_size = config.voxel_size;
  options.exterior_band = config.exterior_band;
  options.interior_band = config.interior_band;
  options.cache_dir = config.cache_dir;
  TerrainSdf out;
  try {
    out.sdf = make_signed_distance(terrain, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("terrain.backend: ") + e.what());
  }
  out.backend = out.sdf->name();
  return out;
}

}  // namespace motionopt
