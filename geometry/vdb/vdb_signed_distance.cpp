#include "geometry/vdb/vdb_signed_distance.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tree/ValueAccessor.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "geometry/fnv1a_hash.h"
#include "geometry/mesh_hash.h"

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

// The start of every grid's cache key: what kind of grid (tag), its voxel size and bands.
template <std::size_t N>
Fnv1a grid_options_hash(const char (&tag)[N], const SdfOptions& o) {
  Fnv1a f;
  f.bytes(tag, N);
  f.value(o.voxel_size);
  f.value(o.exterior_band);
  f.value(o.interior_band);
  return f;
}

std::uint64_t grid_key(const TriangleMesh& mesh, const SdfOptions& o) {
  // v2: the file carries the world transform and band metadata (open_grid_file reads them).
  Fnv1a f = grid_options_hash("motionopt-vdb-sdf-v2", o);
  f.value(kMeshToVolumeFlags);
  f.value(static_cast<std::uint32_t>(OPENVDB_LIBRARY_VERSION_NUMBER));
  hash_mesh(f, mesh);
  return f.h;
}

std::string where(const TriangleMesh& mesh) { return "vdb SDF of mesh '" + mesh.source + "'"; }

std::string cache_name(std::uint64_t key) {
  char name[64];
  std::snprintf(name, sizeof(name), "sdf-%016llx.vdb", static_cast<unsigned long long>(key));
  return name;
}

void check_options(const std::string& where, const SdfOptions& options) {
  if (!(options.voxel_size > 0.0))
    throw std::invalid_argument(where + ": SdfOptions.voxel_size must be > 0, got " +
                                std::to_string(options.voxel_size));
  for (double band : {options.exterior_band, options.interior_band})
    if (!(band >= 3.0 * options.voxel_size * (1.0 - 1e-9)))
      throw std::invalid_argument(where +
                                  ": SdfOptions.exterior_band and interior_band must be at "
                                  "least 3 voxels (" +
                                  std::to_string(3.0 * options.voxel_size) + " m), got " +
                                  std::to_string(band));
}

std::uint64_t solids_grid_key(const std::vector<VdbSolid>& solids, std::uint64_t content_key,
                              const SdfOptions& o) {
  Fnv1a f = grid_options_hash("motionopt-vdb-solids-v1", o);
  f.value(static_cast<std::uint32_t>(OPENVDB_LIBRARY_VERSION_NUMBER));
  f.value(content_key);
  f.value(solids.size());
  for (const VdbSolid& s : solids) {
    f.bytes(s.lo.data(), 3 * sizeof(double));
    f.bytes(s.hi.data(), 3 * sizeof(double));
  }
  return f.h;
}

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
  // Reads the cached grid of `key` when there is one (an unreadable file is rebuilt).
  void open_cache(const SdfOptions& options, std::uint64_t key);
  // Names the grid, gives it its world transform and band metadata, and caches it.
  void finish(const SdfOptions& options);
  void fill_from_solids(const std::vector<VdbSolid>& solids, const SdfOptions& options);
  // Returns false when the grid cannot answer p (some voxel outside the trusted band).
  bool sample(const Accessor& acc, const Eigen::Vector3d& p, double& value,
              Eigen::Vector3d* gradient) const;
};

void VdbSignedDistance::Impl::open_cache(const SdfOptions& options, std::uint64_t key) {
  if (options.cache_dir.empty()) return;
  cache_file = (std::filesystem::path(options.cache_dir) / cache_name(key)).string();
  if (!std::filesystem::exists(cache_file)) return;
  try {
    openvdb::io::File file(cache_file);
    file.open(/*delayLoad=*/false);
    grid = openvdb::gridPtrCast<Grid>(file.readGrid(kGridName));
    file.close();
    from_cache = grid != nullptr;
  } catch (const std::exception&) {
    grid = nullptr;  // unreadable cache entry: rebuild and overwrite it
  }
}

void VdbSignedDistance::Impl::finish(const SdfOptions& options) {
  grid->setName(kGridName);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  // What open_grid_file needs without the mesh (meshToVolume only read the voxel size
  // from the transform; the points were already in index space).
  auto world = openvdb::math::Transform::createLinearTransform(voxel);
  world->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
  grid->setTransform(world);
  grid->insertMeta(kExteriorBandKey, openvdb::DoubleMetadata(options.exterior_band));
  grid->insertMeta(kInteriorBandKey, openvdb::DoubleMetadata(options.interior_band));
  if (cache_file.empty()) return;
  std::filesystem::create_directories(options.cache_dir);
  // Write then rename, so a concurrent reader never sees a half-written file.
  const std::string tmp = cache_file + ".tmp" + std::to_string(::getpid());
  openvdb::io::File file(tmp);
  file.write(openvdb::GridCPtrVec{grid});
  file.close();
  std::filesystem::rename(tmp, cache_file);
}

namespace {

// The sign of a signed neighbour among the 26 around voxel n (offset order) whose
// surface-free ball overlaps n's, 0 for none.
int diagonal_sign(const std::vector<double>& d, const std::vector<signed char>& sign, int n,
                  double voxel) {
  constexpr int kDim = static_cast<int>(Leaf::DIM);
  const int x = n >> 6, y = (n >> 3) & 7, z = n & 7;
  for (int a = std::max(x - 1, 0); a <= std::min(x + 1, kDim - 1); ++a)
    for (int b = std::max(y - 1, 0); b <= std::min(y + 1, kDim - 1); ++b)
      for (int c = std::max(z - 1, 0); c <= std::min(z + 1, kDim - 1); ++c) {
        const int m = 64 * a + 8 * b + c;
        const double apart =
            voxel * std::sqrt(static_cast<double>((a - x) * (a - x) + (b - y) * (b - y) +
                                                  (c - z) * (c - z)));
        if (sign[m] && std::abs(d[m]) + d[n] > (1.0 + 1e-6) * apart) return sign[m];
      }
  return 0;
}

// Signs for one leaf's distances d (unsigned_distances at its voxel centres, offset order): no
// surface lies within d of a voxel, so two neighbours whose distances add up to more than a
// voxel have one sign (their balls overlap); a voxel no sign reaches asks the SDF for its own.
void sign_by_spreading(const SignedDistance& sdf, const std::vector<Eigen::Vector3d>& centres,
                       std::vector<double>& d, double voxel, std::vector<signed char>& sign,
                       std::vector<int>& stack) {
  constexpr int kDim = static_cast<int>(Leaf::DIM);
  const double reach = (1.0 + 1e-6) * voxel;  // a margin for rounding in d
  const double on_surface = 1e-6 * voxel;
  std::fill(sign.begin(), sign.end(), 0);
  for (;;) {
    // The farthest voxel without a sign: far from the surface its sign is cheap to find (the
    // winding number opens few nodes) and it carries far.
    int seed = -1;
    for (int n = 0; n < static_cast<int>(Leaf::SIZE); ++n)
      if (!sign[n] && (seed < 0 || d[n] > d[seed])) seed = n;
    if (seed < 0) break;
    // On the surface (the grid's planes often hold faces; rounding leaves ~1e-16): a value
    // this small reads the same with either sign.
    if (d[seed] < on_surface) {
      sign[seed] = 1;
      continue;
    }
    // A diagonal neighbour's ball may reach it where no face neighbour's did (near a tilted
    // face); else its sign is asked halfway to the edge of its ball, off the grid's planes: a
    // voxel centre may lie exactly on a face buried between touching solids (stairs at
    // multiples of the voxel), where the winding number is undefined.
    sign[seed] = diagonal_sign(d, sign, seed, voxel);
    if (!sign[seed]) {
      const Eigen::Vector3d off = 0.5 * d[seed] * Eigen::Vector3d(0.5377, 0.2531, 0.8044);
      const Eigen::Vector3d probe = centres[seed] + off;
      double value = 0.0;
      sdf.query(&probe, 1, &value, nullptr);
      sign[seed] = value < 0.0 ? -1 : 1;
    }
    if (sign[seed] < 0) d[seed] = -d[seed];
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      const int x = n >> 6, y = (n >> 3) & 7, z = n & 7;  // offset = 64 x + 8 y + z
      const int neighbours[6][2] = {{x > 0, -64},      {x < kDim - 1, 64}, {y > 0, -8},
                                    {y < kDim - 1, 8}, {z > 0, -1},        {z < kDim - 1, 1}};
      for (const auto& [inside_leaf, step] : neighbours) {
        const int m = n + step;
        // The two surface-free balls overlap: one sign holds in both.
        if (!inside_leaf || sign[m] || !(std::abs(d[n]) + d[m] > reach)) continue;
        sign[m] = sign[n];
        if (sign[n] < 0) d[m] = -d[m];
        stack.push_back(m);
      }
    }
  }
}

}  // namespace

// Leaf by leaf: the solids whose grown box reaches the leaf (a shared SDF once), their values
// at its centre to skip leaves wholly beyond the bands and solids that cannot be the minimum
// there (every value is 1-Lipschitz: it changes by at most the leaf's half diagonal r across
// it), then the rest at every voxel centre, in one batch per solid: signed values, or where
// the SDF has them, unsigned distances (capped at the bands) signed by sign_by_spreading.
void VdbSignedDistance::Impl::fill_from_solids(const std::vector<VdbSolid>& solids,
                                               const SdfOptions& options) {
  const double exterior = options.exterior_band, interior = options.interior_band;
  constexpr int kDim = static_cast<int>(Leaf::DIM);
  struct Entry {
    std::array<int, 3> leaf;  // leaf origin, index space
    int solid;
    bool operator<(const Entry& o) const {
      return leaf != o.leaf ? leaf < o.leaf : solid < o.solid;
    }
  };
  std::vector<Entry> entries;
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const Eigen::Vector3d lo = ((solids[i].lo - origin) * inv_voxel).array() - exterior * inv_voxel;
    const Eigen::Vector3d hi = ((solids[i].hi - origin) * inv_voxel).array() + exterior * inv_voxel;
    std::array<int, 3> first, last;
    for (int a = 0; a < 3; ++a) {
      first[a] = static_cast<int>(std::floor(lo[a])) & ~(kDim - 1);
      last[a] = static_cast<int>(std::ceil(hi[a])) & ~(kDim - 1);
    }
    for (int x = first[0]; x <= last[0]; x += kDim)
      for (int y = first[1]; y <= last[1]; y += kDim)
        for (int z = first[2]; z <= last[2]; z += kDim)
          entries.push_back({{x, y, z}, static_cast<int>(i)});
  }
  std::sort(entries.begin(), entries.end());
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k < entries.size(); ++k)
    if (k == 0 || entries[k].leaf != entries[k - 1].leaf) starts.push_back(k);
  starts.push_back(entries.size());
  const std::size_t leaves = starts.size() - 1;

  const float outside_value = static_cast<float>(exterior);
  const float inside_value = static_cast<float>(-interior);
  const double r = 0.5 * (kDim - 1) * std::sqrt(3.0) * voxel;
  // Distances at or beyond both bands only decide a voxel's sign (and a capped distance still
  // bounds how far that sign carries).
  const double cap_distance = std::max(exterior, interior);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  enum : char { kNothing, kInsideTile, kLeaf };
  std::vector<char> kind(leaves, kNothing);
  std::vector<Leaf*> built(leaves, nullptr);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves, 16), [&](const auto& range) {
    std::vector<Eigen::Vector3d> centres(Leaf::SIZE);
    std::vector<double> phi(Leaf::SIZE), v(Leaf::SIZE);
    struct Near {
      double lo;  // a lower bound on the part's value at the leaf centre
      int solid;
    };
    std::vector<Near> near;
    std::vector<signed char> sign(Leaf::SIZE);
    std::vector<int> stack;
    for (std::size_t g = range.begin(); g != range.end(); ++g) {
      const std::array<int, 3>& o = entries[starts[g]].leaf;
      const Eigen::Vector3d corner = origin + voxel * Eigen::Vector3d(o[0], o[1], o[2]);
      const Eigen::Vector3d centre = corner + Eigen::Vector3d::Constant(0.5 * (kDim - 1) * voxel);
      near.clear();
      // Bounds on the union's value at the centre: lo for skipping the leaf, hi for making it
      // an inside tile and for the cut below which a part may be the minimum.
      double phi_lo = std::numeric_limits<double>::infinity(), phi_hi = phi_lo;
      for (std::size_t k = starts[g]; k < starts[g + 1]; ++k) {
        const int i = entries[k].solid;
        const SignedDistance& sdf = *solids[i].sdf;
        // Parts sharing one SDF (a mesh's components, all answered by its union surface)
        // give the same values: the first part of the leaf evaluates it.
        if (std::any_of(near.begin(), near.end(),
                        [&](const Near& n) { return solids[n.solid].sdf == solids[i].sdf; }))
          continue;
        // Near the surface the leaf is filled whatever the sign, and an unsigned distance
        // (no winding number) bounds the value from both sides.
        double d = 0.0;
        const bool bounded = sdf.unsigned_distances(&centre, 1, kInfinity, &d) &&
                             d < std::min(exterior, interior) + r;
        if (!bounded) sdf.query(&centre, 1, &d, nullptr);
        near.push_back({bounded ? -d : d, i});
        phi_lo = std::min(phi_lo, near.back().lo);
        phi_hi = std::min(phi_hi, d);
      }
      if (phi_lo - r >= exterior) continue;
      if (phi_hi + r <= -interior) {
        kind[g] = kInsideTile;
        continue;
      }
      for (int n = 0; n < static_cast<int>(Leaf::SIZE); ++n) {
        const openvdb::Coord c = Leaf::offsetToLocalCoord(n);
        centres[n] = corner + voxel * Eigen::Vector3d(c.x(), c.y(), c.z());
      }
      std::fill(phi.begin(), phi.end(), std::numeric_limits<double>::infinity());
      const double cut = std::min(phi_hi + r, exterior);
      for (const auto& [lo, i] : near) {
        if (!(lo - r < cut)) continue;
        if (solids[i].sdf->unsigned_distances(centres.data(), centres.size(), cap_distance,
                                              v.data()))
          sign_by_spreading(*solids[i].sdf, centres, v, voxel, sign, stack);
        else
          solids[i].sdf->query(centres.data(), centres.size(), v.data(), nullptr);
        for (std::size_t n = 0; n < phi.size(); ++n) phi[n] = std::min(phi[n], v[n]);
      }
      auto leaf = std::make_unique<Leaf>(openvdb::Coord(o[0], o[1], o[2]), outside_value, false);
      bool any_active = false, all_inside = true;
      for (int n = 0; n < static_cast<int>(Leaf::SIZE); ++n) {
        const double p = phi[n];
        if (p < exterior && p > -interior) {
          leaf->setValueOn(n, static_cast<float>(p));
          any_active = true;
        } else {
          leaf->setValueOff(n, p < 0.0 ? inside_value : outside_value);
        }
        all_inside = all_inside && p <= -interior;
      }
      if (any_active) {
        kind[g] = kLeaf;
        built[g] = leaf.release();
      } else if (all_inside) {
        kind[g] = kInsideTile;
      }
    }
  });
  grid = Grid::create(outside_value);
  Tree& tree = grid->tree();
  for (std::size_t g = 0; g < leaves; ++g) {
    const std::array<int, 3>& o = entries[starts[g]].leaf;
    if (kind[g] == kLeaf) tree.addLeaf(built[g]);  // the tree owns it
    if (kind[g] == kInsideTile)
      tree.addTile(/*level=*/1, openvdb::Coord(o[0], o[1], o[2]), inside_value, false);
  }
}

VdbSignedDistance::VdbSignedDistance(const std::vector<VdbSolid>& solids,
                                     std::uint64_t content_key, const SdfOptions& options,
                                     std::shared_ptr<const SignedDistance> far_field)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string where = "vdb SDF of a union of " + std::to_string(solids.size()) + " solids";
  if (solids.empty()) throw std::invalid_argument(where + ": no solids");
  check_options(where, options);
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const VdbSolid& s = solids[i];
    if (!s.sdf) throw std::invalid_argument(where + ": solid " + std::to_string(i) + " has no SDF");
    // 1e8 voxels across keeps every index an int.
    if (!(s.lo.allFinite() && s.hi.allFinite() && (s.lo.array() <= s.hi.array()).all() &&
          ((s.hi - s.lo) / options.voxel_size).maxCoeff() < 1e8))
      throw std::invalid_argument(where + ": solid " + std::to_string(i) +
                                  ": expected a finite box lo <= hi under 1e8 voxels across");
    if (!((s.lo.cwiseAbs().cwiseMax(s.hi.cwiseAbs()) / options.voxel_size).maxCoeff() < 1e8))
      throw std::invalid_argument(where + ": solid " + std::to_string(i) +
                                  ": its box lies beyond 1e8 voxels from the origin");
  }
  initialize_openvdb();
  m.far_field = std::move(far_field);
  m.voxel = options.voxel_size;
  m.inv_voxel = 1.0 / options.voxel_size;
  m.set_bands(options.exterior_band, options.interior_band);
  m.origin = Eigen::Vector3d::Zero();
  m.open_cache(options, solids_grid_key(solids, content_key, options));
  if (m.grid) return;
  m.fill_from_solids(solids, options);
  m.finish(options);
}


VdbSignedDistance::VdbSignedDistance(const TriangleMesh& mesh, const SdfOptions& options,
                                     std::shared_ptr<const SignedDistance> far_field)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw std::invalid_argument(where(mesh) + ": vertices and triangles must not be empty");
  check_options(where(mesh), options);
  initialize_openvdb();
  m.far_field = std::move(far_field);
  m.voxel = options.voxel_size;
  m.inv_voxel = 1.0 / options.voxel_size;
  m.set_bands(options.exterior_band, options.interior_band);
  Eigen::Vector3d lo = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v);
  m.origin = lo;
  m.open_cache(options, grid_key(mesh, options));
  if (m.grid) return;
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
  m.finish(options);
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
double VdbSignedDistance::voxel_size() const { return impl_->voxel; }
double VdbSignedDistance::background() const { return impl_->grid->background(); }

bool VdbSignedDistance::grid_box(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  const Impl& m = *impl_;
  openvdb::CoordBBox box;
  m.grid->tree().evalLeafBoundingBox(box);  // leaves (band voxels)
  Tree::ValueAllCIter tile = m.grid->tree().cbeginValueAll();
  tile.setMaxDepth(Tree::ValueAllCIter::LEAF_DEPTH - 1);  // tiles only (inside ones)
  for (; tile; ++tile) {
    if (!(*tile < m.grid->background())) continue;  // nodes' empty slots hold the background
    openvdb::CoordBBox b;
    tile.getBoundingBox(b);
    box.expand(b);
  }
  if (box.empty()) return false;
  // Interpolation reaches one voxel beyond the last value that is not background.
  *lo = m.origin + m.voxel * Eigen::Vector3d(box.min().x() - 1, box.min().y() - 1, box.min().z() - 1);
  *hi = m.origin + m.voxel * Eigen::Vector3d(box.max().x() + 1, box.max().y() + 1, box.max().z() + 1);
  return true;
}

}  // namespace motionopt
