#include "experiments/programs/experiment_terrains.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <filesystem>
#include <stdexcept>

#include "experiments/programs/experiment_output.h"
#include "geometry/mesh_check.h"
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
  if (voxel_size > 0) o.voxel_size = voxel_size;
  o.exterior_band = std::max(o.exterior_band, 3.5 * o.voxel_size);
  o.interior_band = std::max(o.interior_band, 3.5 * o.voxel_size);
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

TriangleMesh tunnel_through_hill_mesh(double length, double width, double depth, double height,
                                      double tunnel_width, double tunnel_height) {
  if (!(tunnel_width < width) || !(tunnel_height < height) || !(depth > 0) || !(length > 0)) {
    throw std::invalid_argument(
        "tunnel_through_hill_mesh: need tunnel_width < width, tunnel_height < height, "
        "depth > 0, length > 0");
  }
  // Extrude the cross-section (a rectangle with a rectangular hole, in y-z) along x.
  const double W = 0.5 * width, w = 0.5 * tunnel_width, L = 0.5 * length;
  const Eigen::Vector2d outer[4] = {{-W, -depth}, {W, -depth}, {W, height}, {-W, height}};
  const Eigen::Vector2d inner[4] = {{-w, 0.0}, {w, 0.0}, {w, tunnel_height}, {-w, tunnel_height}};
  TriangleMesh m;
  m.source = "tunnel_through_hill_mesh";
  auto vertex = [&](const Eigen::Vector2d& yz, int end) {  // end 0: x = -L, 1: x = +L
    m.vertices.emplace_back(end ? L : -L, yz.x(), yz.y());
    return static_cast<int>(m.vertices.size()) - 1;
  };
  int o[2][4], in[2][4];
  for (int e = 0; e < 2; ++e) {
    for (int k = 0; k < 4; ++k) {
      o[e][k] = vertex(outer[k], e);
      in[e][k] = vertex(inner[k], e);
    }
  }
  // Two triangles a-b-c, a-c-d, flipped when their normal points against `out`.
  auto quad = [&](int a, int b, int c, int d, const Eigen::Vector3d& out) {
    const Eigen::Vector3d& pa = m.vertices[a];
    const Eigen::Vector3d n = (m.vertices[b] - pa).cross(m.vertices[c] - pa);
    if (n.dot(out) < 0) std::swap(b, d);
    m.triangles.emplace_back(a, b, c);
    m.triangles.emplace_back(a, c, d);
  };
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    const Eigen::Vector2d mid_o = 0.5 * (outer[k] + outer[k1]);
    const Eigen::Vector2d mid_i = 0.5 * (inner[k] + inner[k1]);
    const Eigen::Vector2d centre_o(0.0, 0.5 * (height - depth));
    const Eigen::Vector2d centre_i(0.0, 0.5 * tunnel_height);
    const Eigen::Vector2d out_o = mid_o - centre_o, out_i = centre_i - mid_i;
    quad(o[0][k], o[0][k1], o[1][k1], o[1][k], {0.0, out_o.x(), out_o.y()});
    quad(in[0][k], in[0][k1], in[1][k1], in[1][k], {0.0, out_i.x(), out_i.y()});
    quad(o[0][k], o[0][k1], in[0][k1], in[0][k], -Eigen::Vector3d::UnitX());
    quad(o[1][k], o[1][k1], in[1][k1], in[1][k], Eigen::Vector3d::UnitX());
  }
  const MeshReport report = check_mesh(m);
  if (!report.watertight()) {
    throw std::logic_error("tunnel_through_hill_mesh: not watertight: " + report.summary());
  }
  return m;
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
