#include "geometry/vdb/vdb_signed_distance.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tree/ValueAccessor.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace motionopt {
namespace {

using Grid = openvdb::FloatGrid;
using Tree = openvdb::FloatTree;
using Leaf = Tree::LeafNodeType;
using Accessor = openvdb::tree::ValueAccessor<const Tree, /*IsSafe=*/false>;

constexpr int kMeshToVolumeFlags = openvdb::tools::DISABLE_RENORMALIZATION;
constexpr const char* kGridName = "sdf";
constexpr const char* kExteriorBandKey = "motionopt_exterior_band";
constexpr const char* kInteriorBandKey = "motionopt_interior_band";

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof(v));
  }
};

std::uint64_t grid_key(const TriangleMesh& mesh, const SdfOptions& o) {
  Fnv1a f;
  // v2: the file carries the world transform and band metadata (open_grid_file reads them).
  const char tag[] = "motionopt-vdb-sdf-v2";
  f.bytes(tag, sizeof(tag));
  f.value(o.voxel_size);
  f.value(o.exterior_band);
  f.value(o.interior_band);
  f.value(kMeshToVolumeFlags);
  f.value(static_cast<std::uint32_t>(OPENVDB_LIBRARY_VERSION_NUMBER));
  f.value(mesh.vertices.size());
  f.value(mesh.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices) f.bytes(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) f.bytes(t.data(), 3 * sizeof(int));
  return f.h;
}

std::string where(const TriangleMesh& mesh) { return "vdb SDF of mesh '" + mesh.source + "'"; }

}  // namespace

struct VdbSignedDistance::Impl {
  Grid::Ptr grid;
  Eigen::Vector3d origin;  // world position of index (0, 0, 0)
  double voxel = 0.0, inv_voxel = 0.0;
  float exterior_limit = 0.0f, interior_limit = 0.0f;  // trusted |value| per side
  std::shared_ptr<const SignedDistance> far_field;
  bool from_cache = false;
  std::string cache_file;

  void set_bands(double exterior_band, double interior_band) {
    exterior_limit = static_cast<float>(exterior_band - voxel);
    interior_limit = static_cast<float>(interior_band - voxel);
  }
  // Returns false when the grid cannot answer p (some voxel outside the trusted band).
  bool sample(const Accessor& acc, const Eigen::Vector3d& p, double& value,
              Eigen::Vector3d* gradient) const;
};

VdbSignedDistance::VdbSignedDistance(const TriangleMesh& mesh, const SdfOptions& options,
                                     std::shared_ptr<const SignedDistance> far_field)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw std::invalid_argument(where(mesh) + ": vertices and triangles must not be empty");
  if (!(options.voxel_size > 0.0))
    throw std::invalid_argument(where(mesh) + ": SdfOptions.voxel_size must be > 0, got " +
                                std::to_string(options.voxel_size));
  for (double band : {options.exterior_band, options.interior_band})
    if (!(band >= 3.0 * options.voxel_size * (1.0 - 1e-9)))
      throw std::invalid_argument(where(mesh) +
                                  ": SdfOptions.exterior_band and interior_band must be at "
                                  "least 3 voxels (" +
                                  std::to_string(3.0 * options.voxel_size) + " m), got " +
                                  std::to_string(band));
  initialize_openvdb();
  m.far_field = std::move(far_field);
  m.voxel = options.voxel_size;
  m.inv_voxel = 1.0 / options.voxel_size;
  m.set_bands(options.exterior_band, options.interior_band);
  Eigen::Vector3d lo = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v);
  m.origin = lo;

  if (!options.cache_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof(name), "sdf-%016llx.vdb",
                  static_cast<unsigned long long>(grid_key(mesh, options)));
    m.cache_file = (std::filesystem::path(options.cache_dir) / name).string();
    if (std::filesystem::exists(m.cache_file)) {
      try {
        openvdb::io::File file(m.cache_file);
        file.open(/*delayLoad=*/false);
        m.grid = openvdb::gridPtrCast<Grid>(file.readGrid(kGridName));
        file.close();
        m.from_cache = m.grid != nullptr;
      } catch (const std::exception&) {
        m.grid = nullptr;  // unreadable cache entry: rebuild and overwrite it
      }
    }
  }
  if (!m.grid) {
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const Eigen::Vector3d q = (v - m.origin) * m.inv_voxel;
      points.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()),
                          static_cast<float>(q.z()));
    }
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k)
        if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= points.size())
          throw std::invalid_argument(where(mesh) + ": a triangle indexes vertex " +
                                      std::to_string(t[k]) + " of " +
                                      std::to_string(points.size()));
      triangles.emplace_back(t[0], t[1], t[2]);
    }
    auto transform = openvdb::math::Transform::createLinearTransform(m.voxel);
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points,
                                                                                       triangles);
    m.grid = openvdb::tools::meshToVolume<Grid>(
        adapter, *transform, static_cast<float>(options.exterior_band * m.inv_voxel),
        static_cast<float>(options.interior_band * m.inv_voxel), kMeshToVolumeFlags);
    m.grid->setName(kGridName);
    m.grid->setGridClass(openvdb::GRID_LEVEL_SET);
    // What open_grid_file needs without the mesh (meshToVolume only read the voxel size
    // from the transform; the points were already in index space).
    auto world = openvdb::math::Transform::createLinearTransform(m.voxel);
    world->postTranslate(openvdb::Vec3d(m.origin.x(), m.origin.y(), m.origin.z()));
    m.grid->setTransform(world);
    m.grid->insertMeta(kExteriorBandKey, openvdb::DoubleMetadata(options.exterior_band));
    m.grid->insertMeta(kInteriorBandKey, openvdb::DoubleMetadata(options.interior_band));
    if (!m.cache_file.empty()) {
      std::filesystem::create_directories(options.cache_dir);
      // Write then rename, so a concurrent reader never sees a half-written file.
      const std::string tmp = m.cache_file + ".tmp" + std::to_string(::getpid());
      openvdb::io::File file(tmp);
      file.write(openvdb::GridCPtrVec{m.grid});
      file.close();
      std::filesystem::rename(tmp, m.cache_file);
    }
  }
}

VdbSignedDistance::VdbSignedDistance() : impl_(std::make_unique<Impl>()) {}
VdbSignedDistance::~VdbSignedDistance() = default;

std::unique_ptr<VdbSignedDistance> VdbSignedDistance::open_grid_file(const std::string& path) {
  auto fail = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error(path + ": " + what);
  };
  initialize_openvdb();
  Grid::Ptr grid;
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
    if (!file.hasGrid(kGridName)) {
      file.close();
      throw fail(std::string("no grid named \"") + kGridName +
                 "\" (expected a grid file written by the vdb SDF cache)");
    }
    grid = openvdb::gridPtrCast<Grid>(file.readGrid(kGridName));
    file.close();
  } catch (const openvdb::Exception& e) {
    throw fail(std::string("cannot read the OpenVDB file: ") + e.what());
  }
  if (!grid) throw fail(std::string("grid \"") + kGridName + "\": expected a float grid");
  const openvdb::math::Transform& transform = grid->transform();
  const double voxel = transform.voxelSize()[0];
  if (!transform.isLinear() || !transform.hasUniformScale() || !(voxel > 0.0) ||
      !std::isfinite(voxel))
    throw fail(std::string("grid \"") + kGridName +
               "\": expected a linear transform with uniform positive voxel size");
  auto band = [&](const char* key) {
    const auto meta = grid->getMetadata<openvdb::DoubleMetadata>(key);
    if (!meta)
      throw fail(std::string("grid \"") + kGridName + "\": metadata " + key +
                 ": missing (a cache file from before grids carried their bands; delete it "
                 "and rebuild it from the mesh with cache_dir set)");
    const double value = meta->value();
    if (!(value >= 3.0 * voxel * (1.0 - 1e-9)) || !std::isfinite(value))
      throw fail(std::string("grid \"") + kGridName + "\": metadata " + key +
                 ": expected at least 3 voxels (" + std::to_string(3.0 * voxel) + " m), got " +
                 std::to_string(value));
    return value;
  };
  const double exterior = band(kExteriorBandKey), interior = band(kInteriorBandKey);

  std::unique_ptr<VdbSignedDistance> sdf(new VdbSignedDistance());
  Impl& m = *sdf->impl_;
  m.grid = grid;
  m.voxel = voxel;
  m.inv_voxel = 1.0 / voxel;
  const openvdb::Vec3d origin = transform.indexToWorld(openvdb::Vec3d(0.0, 0.0, 0.0));
  m.origin = Eigen::Vector3d(origin.x(), origin.y(), origin.z());
  m.set_bands(exterior, interior);
  m.from_cache = true;
  m.cache_file = path;
  return sdf;
}

bool VdbSignedDistance::Impl::sample(const Accessor& acc, const Eigen::Vector3d& p, double& value,
                                     Eigen::Vector3d* gradient) const {
  const Eigen::Vector3d q = (p - origin) * inv_voxel;
  if (!(q.cwiseAbs().maxCoeff() < 1e9)) return false;
  const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  const double tx = q.x() - fx, ty = q.y() - fy, tz = q.z() - fz;
  // v[a][b][c] at voxel (x + a, y + b, z + c).
  float v[2][2][2];
  const openvdb::Coord ijk(x, y, z);
  const Leaf* leaf = acc.probeConstLeaf(ijk);
  if (leaf && (x & 7) != 7 && (y & 7) != 7 && (z & 7) != 7) {
    const float* data = leaf->buffer().data();
    const openvdb::Index o = Leaf::coordToOffset(ijk);  // x stride 64, y stride 8, z 1
    v[0][0][0] = data[o];
    v[0][0][1] = data[o + 1];
    v[0][1][0] = data[o + 8];
    v[0][1][1] = data[o + 9];
    v[1][0][0] = data[o + 64];
    v[1][0][1] = data[o + 65];
    v[1][1][0] = data[o + 72];
    v[1][1][1] = data[o + 73];
  } else {
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) v[a][b][c] = acc.getValue(openvdb::Coord(x + a, y + b, z + c));
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c)
        if (!(v[a][b][c] < exterior_limit && v[a][b][c] > -interior_limit)) return false;
  // Trilinear interpolant: first along z, then y, then x.
  const double c00 = v[0][0][0] + tz * (v[0][0][1] - v[0][0][0]);
  const double c01 = v[0][1][0] + tz * (v[0][1][1] - v[0][1][0]);
  const double c10 = v[1][0][0] + tz * (v[1][0][1] - v[1][0][0]);
  const double c11 = v[1][1][0] + tz * (v[1][1][1] - v[1][1][0]);
  const double c0 = c00 + ty * (c01 - c00);
  const double c1 = c10 + ty * (c11 - c10);
  value = c0 + tx * (c1 - c0);
  if (gradient) {
    const double dz00 = v[0][0][1] - v[0][0][0], dz01 = v[0][1][1] - v[0][1][0];
    const double dz10 = v[1][0][1] - v[1][0][0], dz11 = v[1][1][1] - v[1][1][0];
    const double dz0 = dz00 + ty * (dz01 - dz00), dz1 = dz10 + ty * (dz11 - dz10);
    const double dy0 = c01 - c00, dy1 = c11 - c10;
    *gradient =
        Eigen::Vector3d(c1 - c0, dy0 + tx * (dy1 - dy0), dz0 + tx * (dz1 - dz0)) * inv_voxel;
  }
  return true;
}

void VdbSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                              Eigen::Vector3d* gradients) const {
  const Impl& m = *impl_;
  // One unregistered accessor per call: the tree is never modified after construction.
  Accessor acc(m.grid->tree());
  // Points the grid cannot answer go to the far field in batches (it warm-starts within one).
  constexpr std::size_t kFarBatch = 256;
  std::size_t far_index[kFarBatch];
  Eigen::Vector3d far_points[kFarBatch], far_gradients[kFarBatch];
  double far_values[kFarBatch];
  std::size_t far_count = 0;
  auto flush = [&] {
    m.far_field->query(far_points, far_count, far_values, gradients ? far_gradients : nullptr);
    for (std::size_t k = 0; k < far_count; ++k) {
      values[far_index[k]] = far_values[k];
      if (gradients) gradients[far_index[k]] = far_gradients[k];
    }
    far_count = 0;
  };
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Vector3d* g = gradients ? gradients + i : nullptr;
    if (m.sample(acc, points[i], values[i], g)) continue;
    if (m.far_field) {
      far_index[far_count] = i;
      far_points[far_count++] = points[i];
      if (far_count == kFarBatch) flush();
      continue;
    }
    // No far field: the clamped grid (background +-band, gradient fading to zero).
    if (!points[i].allFinite()) {
      values[i] = std::numeric_limits<double>::quiet_NaN();
      if (g) g->setConstant(values[i]);
      continue;
    }
    // Beyond 1e9 voxels every corner is background; the clamp keeps the index an int.
    const Eigen::Vector3d q = ((points[i] - m.origin) * m.inv_voxel).cwiseMax(-1e9).cwiseMin(1e9);
    const openvdb::Vec3d xyz(q.x(), q.y(), q.z());
    const openvdb::Coord c = openvdb::Coord::floor(xyz);
    float corner[2][2][2];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int d = 0; d < 2; ++d) corner[a][b][d] = acc.getValue(c.offsetBy(a, b, d));
    const double tx = q.x() - c.x(), ty = q.y() - c.y(), tz = q.z() - c.z();
    double val = 0.0;
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int d = 0; d < 2; ++d) {
          const double wx = a ? tx : 1 - tx, wy = b ? ty : 1 - ty, wz = d ? tz : 1 - tz;
          val += wx * wy * wz * corner[a][b][d];
          grad += corner[a][b][d] * Eigen::Vector3d((a ? 1 : -1) * wy * wz, (b ? 1 : -1) * wx * wz,
                                                    (d ? 1 : -1) * wx * wy);
        }
    values[i] = val;
    if (g) *g = grad * m.inv_voxel;
  }
  if (far_count > 0) flush();
}

std::size_t VdbSignedDistance::memory_bytes() const {
  return grid_memory_bytes() + (impl_->far_field ? impl_->far_field->memory_bytes() : 0);
}
std::string VdbSignedDistance::report() const {
  return impl_->far_field ? impl_->far_field->report() : std::string();
}
std::size_t VdbSignedDistance::grid_memory_bytes() const {
  return static_cast<std::size_t>(impl_->grid->memUsage());
}
std::size_t VdbSignedDistance::active_voxel_count() const {
  return static_cast<std::size_t>(impl_->grid->activeVoxelCount());
}
bool VdbSignedDistance::loaded_from_cache() const { return impl_->from_cache; }
std::string VdbSignedDistance::cache_file() const { return impl_->cache_file; }
double VdbSignedDistance::exterior_limit() const { return impl_->exterior_limit; }
double VdbSignedDistance::interior_limit() const { return impl_->interior_limit; }

}  // namespace motionopt
