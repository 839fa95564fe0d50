#include "experiments/programs/experiment_terrains.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <filesystem>
#include <stdexcept>

#include "experiments/programs/experiment_output.h"
#include "geometry/procedural_terrain.h"
#include "io/motion_file.h"
#include "kinematics/mjcf_loader.h"

namespace motionopt::experiments {

Terrain heightfield_terrain(const Heightfield& heightfield, const std::string& source) {
  return terrain_from_heightfield(heightfield, kFloorDepth, source);
}

Terrain mesh_terrain(TriangleMesh mesh, const std::string& source) {
  mesh.source = source;
  return terrain_from_mesh(std::move(mesh));
}

SdfOptions backend_options(const std::string& backend, double voxel_size) {
  SdfOptions o;
  o.backend = backend;
  if (backend == "vdb-coarse") {
    o.backend = "vdb";
    o.vdb_far_field = "coarse";
  }
  if (voxel_size > 0) o.voxel_size = voxel_size;
  o.exterior_band = std::max(o.exterior_band, 3.5 * o.voxel_size);
  o.interior_band = std::max(o.interior_band, 3.5 * o.voxel_size);
  o.vdb_far_voxel_size = std::max(o.vdb_far_voxel_size, o.voxel_size);
  o.vdb_far_exterior_band = std::max(o.vdb_far_exterior_band, 3.5 * o.vdb_far_voxel_size);
  return o;
}

std::vector<NamedTerrain> parc_heightfield_terrains() {
  std::vector<NamedTerrain> out;
  const std::filesystem::path dir = std::filesystem::path(shared_dir()) / "parc" / "motions";
  if (!std::filesystem::is_directory(dir)) return out;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".pkl") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  const Model humanoid = load_mjcf(shared_dir() + "/parc/humanoid.xml");
  for (const auto& f : files) {
    const MotionFile file = read_motion_file(f.string(), humanoid);
    if (!file.terrain) continue;
    std::string stem = f.stem().string();
    std::transform(stem.begin(), stem.end(), stem.begin(), ::tolower);
    out.push_back({"parc-" + stem, "heightfield", heightfield_terrain(*file.terrain, f.string())});
  }
  return out;
}

std::vector<NamedTerrain> procedural_heightfield_terrains() {
  HeightfieldGrid grid;
  grid.nx = 100;
  grid.ny = 100;
  grid.dx = 0.1;
  grid.min_point = Eigen::Vector2d(-5.0 + 0.05, -5.0 + 0.05);
  std::vector<NamedTerrain> out;
  out.push_back({"stairs", "heightfield",
                 heightfield_terrain(stairs_heightfield(grid, 0.15, 3), "stairs")});
  out.push_back({"boxes", "heightfield",
                 heightfield_terrain(boxes_heightfield(grid, 30, 0.1, 1.0, 15, 11), "boxes")});
  out.push_back({"pits", "heightfield",
                 heightfield_terrain(pits_heightfield(grid, 20, 0.6, 12, 13), "pits")});
  return out;
}

NamedTerrain heavy_mesh_terrain(int triangles) {
  std::string name = "mesh-" + (triangles >= 1000000 ? std::to_string(triangles / 1000000) + "M"
                                                      : std::to_string(triangles / 1000) + "k");
  const TriangleMesh mesh = bumpy_terrain_mesh(10.0, static_cast<std::size_t>(triangles), 0.5,
                                               2.0, 17);
  return {name, "mesh", mesh_terrain(mesh, name)};
}

std::vector<std::string> overhang_terrain_names() { return {"ledge", "tunnel", "bridge"}; }

NamedTerrain overhang_terrain(const std::string& name) {
  StructureOptions options;
  if (name == "ledge") return {name, "mesh", mesh_terrain(overhang_ledge_mesh(options), name)};
  if (name == "tunnel") return {name, "mesh", mesh_terrain(tunnel_mesh(options), name)};
  if (name == "bridge") return {name, "mesh", mesh_terrain(bridge_mesh(options), name)};
  throw std::invalid_argument("overhang_terrain: unknown name '" + name +
                              "', expected ledge, tunnel or bridge");
}

Heightfield upper_envelope(const TriangleMesh& mesh, double dx) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  HeightfieldGrid grid;
  grid.dx = dx;
  grid.nx = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) / dx)));
  grid.ny = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / dx)));
  grid.min_point = Eigen::Vector2d(lo.x() + 0.5 * dx, lo.y() + 0.5 * dx);
  return upper_envelope_heightfield(mesh, grid, lo.z());
}

}  // namespace motionopt::experiments
