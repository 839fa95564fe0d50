#include "geometry/sdf_factory.h"

#include "geometry/embree/open_mesh_distance_bound.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "geometry/embree/embree_signed_distance.h"
#include "geometry/embree/open_mesh_distance_bound.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "geometry/terrain.h"
#include "tests/common/far_floor_scene.h"
#include "tests/common/finite_difference.h"
#include "tests/common/sloppy_meshes.h"
#include "tests/common/temp_dir.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

Terrain stairs_terrain() {
  Terrain t;
  t.heightfield = stairs_heightfield(HeightfieldGrid{12, 10, 0.1, Eigen::Vector2d(0, 0)}, 0.15, 3);
  t.source = "test stairs";
  return t;
}

Terrain box_terrain() {
  Terrain t;
  t.mesh = testing::box_mesh(Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d(1, 1, 0.2));
  t.source = "test box terrain";
  return t;
}

SdfOptions backend(const std::string& name) {
  SdfOptions o;
  o.backend = name;
  o.voxel_size = 0.02;
  o.exterior_band = 0.1;
  o.interior_band = 0.06;
  return o;
}

std::string error_of(const Terrain& terrain, const SdfOptions& options) {
  try {
    make_signed_distance(terrain, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MakeSignedDistance, BuildsEveryBackendByName) {
  const Terrain stairs = stairs_terrain();
  for (const std::string name : {"heightfield", "vdb", "mesh-exact", "embree"}) {
    const auto sdf = make_signed_distance(stairs, backend(name));
    EXPECT_EQ(sdf->name(), name);
    EXPECT_GT(sdf->memory_bytes(), 0u);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0.1, 0.5, 0.3), Eigen::Vector3d(0.6, 0.4, 0.21),
          Eigen::Vector3d(0.33, 0.52, 0.1)}) {
      const double exact = heightfield_sdf_brute_force(*stairs.heightfield, p).value;
      EXPECT_NEAR(sdf->value(p), exact, name == "vdb" ? 0.02 : 1e-9) << name;
    }
  }
  for (const std::string name : {"vdb", "mesh-exact", "embree"}) {
    const auto sdf = make_signed_distance(box_terrain(), backend(name));
    EXPECT_EQ(sdf->name(), name);
    const Eigen::Vector3d p(0.5, 0.45, 0.25);
    EXPECT_NEAR(sdf->value(p),
                testing::box_sdf(Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d(1, 1, 0.2), p),
                name == "vdb" ? 0.02 : 1e-9);
  }
}

TEST(MakeSignedDistance, VdbOnAHeightfieldFallsBackToTheExactHeightfieldSdf) {
  const Terrain terrain = stairs_terrain();
  const auto vdb = make_signed_distance(terrain, backend("vdb"));
  const HeightfieldSignedDistance exact(*terrain.heightfield);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, 0.4, 1.5), Eigen::Vector3d(0.75, 0.5, -0.4)}) {
    double v, ve;
    Eigen::Vector3d g, ge;
    vdb->query(&p, 1, &v, &g);
    exact.query(&p, 1, &ve, &ge);
    EXPECT_EQ(v, ve);
    EXPECT_EQ(g, ge);
  }
}

TEST(MakeSignedDistance, RejectsABackendThatCannotTakeTheTerrain) {
  std::string what = error_of(box_terrain(), backend("heightfield"));
  EXPECT_NE(what.find("heightfield"), std::string::npos) << what;
  EXPECT_NE(what.find("test box terrain"), std::string::npos) << what;

  // An open mesh: vdb's flood-filled grid needs it closed; the winding-number backends take it.
  Terrain open = box_terrain();
  open.mesh.triangles.pop_back();
  what = error_of(open, backend("vdb"));
  EXPECT_NE(what.find("vdb"), std::string::npos) << what;
  EXPECT_NE(what.find("closed"), std::string::npos) << what;
  for (const std::string name : {"mesh-exact", "embree"}) EXPECT_EQ(error_of(open, backend(name)), "");
  what = error_of(box_terrain(), backend("octree"));
  EXPECT_NE(what.find("octree"), std::string::npos) << what;
  EXPECT_NE(what.find("embree"), std::string::npos) << what;  // lists the valid names
  EXPECT_NE(error_of(Terrain{}, backend("embree")), "");
}

// Refusals name the terrain and the backend in the user's words, not a function of ours.
TEST(MakeSignedDistance, RefusalsNameTheTerrainAndTheBackend) {
  Terrain open = box_terrain();
  open.mesh.triangles.pop_back();
  const std::string what = error_of(open, backend("vdb"));
  EXPECT_EQ(what.rfind("terrain 'test box terrain', backend \"vdb\": ", 0), 0u) << what;
  EXPECT_NE(what.find("Close the mesh"), std::string::npos) << what;
  EXPECT_EQ(what.find("make_signed_distance"), std::string::npos) << what;
}

// An unbounded plane is the whole half-space on the primitives backend: the bound the factory
// attaches must hold far beyond every other solid (the floor of a long walk), and still prove
// points above the floor outside.
TEST(MakeSignedDistance, PrimitivesBoundsHoldUnderAnUnboundedPlaneFarFromTheOtherSolids) {
  for (const bool block : {false, true}) {
    const Terrain scene = terrain_from_solids(testing::far_floor_scene(0.0, block), "plane scene");
    const auto sdf = make_signed_distance(scene, backend("primitives"));
    ASSERT_NE(sdf->distance_bound(), nullptr);
    std::vector<Eigen::Vector3d> points;
    for (double x = -30; x <= 50; x += 2.5)
      for (double z : {-0.7, -0.01, 0.01, 0.4}) points.emplace_back(x, 1.0, z);
    std::vector<double> phi(points.size()), lower(points.size()), upper(points.size());
    sdf->query(points.data(), points.size(), phi.data(), nullptr);
    sdf->distance_bound()->point_bounds(points.data(), static_cast<int>(points.size()),
                                        lower.data(), upper.data());
    for (size_t k = 0; k < points.size(); ++k) {
      const Eigen::Vector3d& x = points[k];
      EXPECT_LE(lower[k], phi[k]) << x.transpose();
      EXPECT_GE(upper[k], phi[k]) << x.transpose();
      if (std::abs(x.x() - 10) > 1) {
        EXPECT_NEAR(phi[k], x.z(), 1e-12) << x.transpose();
        if (x.z() > 0.3) {
          EXPECT_GT(lower[k], 0.3) << x.transpose();  // still proves points above it outside
        }
      }
    }
  }
}

// The bound the factory attaches to a mesh backend holds on every sloppy and damaged file:
// lower <= phi <= upper at random points. Closed ones get the sampled bound; open ones (whose
// sign also changes away from their faces: a sampled bound broke at points near the sheet's
// holes and the box's missing face) get the open-mesh bound.
TEST(MakeSignedDistance, MeshBoundsHoldOnSloppyAndDamagedFiles) {
  std::vector<testing::SloppyMesh> files = testing::sloppy_meshes();
  for (testing::SloppyMesh& m : testing::damaged_meshes()) files.push_back(std::move(m));
  for (const testing::SloppyMesh& m : files) {
    const Terrain terrain = terrain_from_mesh(m.mesh);
    for (const std::string name : {"embree", "mesh-exact"}) {
      const auto sdf = make_signed_distance(terrain, backend(name));
      const std::string what = m.name + " " + name;
      if (m.open) {
        EXPECT_FALSE(sdf->exact()) << what;
      }
      ASSERT_NE(sdf->distance_bound(), nullptr) << what;
      const bool open_bound = dynamic_cast<const OpenMeshDistanceBound*>(sdf->distance_bound());
      EXPECT_EQ(open_bound, !sdf->exact()) << what;
      const auto points = testing::random_points(m.lo, m.hi, 3000, 41);
      std::vector<double> phi(points.size()), lower(points.size()), upper(points.size());
      sdf->query(points.data(), points.size(), phi.data(), nullptr);
      sdf->distance_bound()->point_bounds(points.data(), static_cast<int>(points.size()),
                                          lower.data(), upper.data());
      for (size_t k = 0; k < points.size(); ++k) {
        EXPECT_LE(lower[k], phi[k]) << what << " at " << points[k].transpose();
        EXPECT_GE(upper[k], phi[k]) << what << " at " << points[k].transpose();
      }
    }
  }
}

TEST(MakeSignedDistance, AGridFileTerrainIsReadByVdbOnly) {
  const std::filesystem::path dir = std::filesystem::path(MOTIONOPT_BINARY_DIR) /
                                    ("test-factory-grid-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SdfOptions o = backend("vdb");
  o.cache_dir = dir.string();
  const auto built = make_signed_distance(stairs_terrain(), o);
  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
  Terrain grid;
  grid.grid_file = std::filesystem::directory_iterator(dir)->path().string();
  grid.source = grid.grid_file;
  SdfOptions other = backend("vdb");
  other.voxel_size = 0.5;  // ignored: the grid keeps its own
  const auto opened = make_signed_distance(grid, other);
  EXPECT_EQ(opened->name(), "vdb");
  int in_band = 0;
  for (double z = -0.1; z < 0.5; z += 0.01) {
    const Eigen::Vector3d p(0.33, 0.52, z);  // crosses a stair
    double v, vb;
    Eigen::Vector3d g, gb;
    opened->query(&p, 1, &v, &g);
    built->query(&p, 1, &vb, &gb);
    if (std::abs(vb) > 0.02) continue;  // where the grid answers (bands 0.1 / 0.06, 2 cm)
    ++in_band;
    EXPECT_EQ(v, vb) << z;
    EXPECT_EQ(g, gb) << z;
  }
  EXPECT_GE(in_band, 3);
  for (const std::string name : {"heightfield", "embree", "mesh-exact"}) {
    const std::string what = error_of(grid, backend(name));
    EXPECT_NE(what.find(grid.grid_file), std::string::npos) << what;
    EXPECT_NE(what.find("only backend \"vdb\""), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

// A cached grid read on its own is clamped to its band: its bound holds near it and far from
// it (where a box distance alone would exceed the clamped value), and proves points outside.
TEST(MakeSignedDistance, AGridFileTerrainGetsABoundThatHolds) {
  const std::string dir = testing::fresh_temp_dir("factory_grid_bound");
  for (const Terrain& source : {stairs_terrain(), box_terrain()}) {
    SdfOptions o = backend("vdb");
    o.cache_dir = dir;
    std::filesystem::remove_all(dir);
    make_signed_distance(source, o);
    Terrain grid;
    grid.grid_file = std::filesystem::directory_iterator(dir)->path().string();
    const auto sdf = make_signed_distance(grid, backend("vdb"));
    ASSERT_NE(sdf->distance_bound(), nullptr) << source.source;
    const auto points = testing::random_points(Eigen::Vector3d(-2, -2, -2),
                                               Eigen::Vector3d(3, 3, 2), 20000, 9);
    std::vector<double> phi(points.size()), lower(points.size()), upper(points.size());
    sdf->query(points.data(), points.size(), phi.data(), nullptr);
    sdf->distance_bound()->point_bounds(points.data(), static_cast<int>(points.size()),
                                        lower.data(), upper.data());
    int proven = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      ASSERT_LE(lower[k], phi[k]) << source.source << " at " << points[k].transpose();
      ASSERT_GE(upper[k], phi[k]) << source.source << " at " << points[k].transpose();
      proven += lower[k] > 0.0;
    }
    EXPECT_GT(proven, static_cast<int>(points.size()) / 2) << source.source;
  }
  std::filesystem::remove_all(dir);
}

TEST(MakeSignedDistance, RefusesAVdbGridAboveTheMemoryLimit) {
  SdfOptions o = backend("vdb");
  o.vdb_max_gigabytes = 1e-4;
  const std::string what = error_of(box_terrain(), o);
  EXPECT_NE(what.find("GB"), std::string::npos) << what;
  EXPECT_NE(what.find("voxel_size"), std::string::npos) << what;
}

TEST(MakeSignedDistance, AZeroVoxelSizeIsNamedNotEstimatedAsInfiniteMemory) {
  SdfOptions o = backend("vdb");
  o.voxel_size = 0.0;
  const std::string what = error_of(box_terrain(), o);
  EXPECT_NE(what.find("voxel_size must be > 0"), std::string::npos) << what;
  EXPECT_EQ(what.find("GB"), std::string::npos) << what;
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

// Same bits for any batch split and thread count, for every backend.
TEST(MakeSignedDistance, EveryBackendIsDeterministicAcrossBatchesAndThreads) {
  const Terrain stairs = stairs_terrain();
  const auto points = testing::random_points(Eigen::Vector3d(-0.2, -0.2, -0.3),
                                             Eigen::Vector3d(1.3, 1.1, 1.5), 3000, 17);
  for (const std::string name : {"heightfield", "vdb", "vdb-coarse", "mesh-exact", "embree"}) {
    SdfOptions o = backend(name == "vdb-coarse" ? "vdb" : name);
    if (name == "vdb-coarse") o.vdb_far_field = "coarse";
    const auto sdf = make_signed_distance(stairs, o);
    std::vector<double> whole(points.size()), split(points.size());
    std::vector<Eigen::Vector3d> gw(points.size()), gs(points.size());
    sdf->query(points.data(), points.size(), whole.data(), gw.data());
    std::vector<std::thread> threads;
    for (int t = 0; t < 3; ++t)
      threads.emplace_back([&, t] {
        for (size_t begin = 61 * t; begin < points.size(); begin += 3 * 61) {
          const size_t n = std::min<size_t>(61, points.size() - begin);
          sdf->query(points.data() + begin, n, split.data() + begin, gs.data() + begin);
        }
      });
    for (auto& th : threads) th.join();
    for (size_t i = 0; i < points.size(); ++i) {
      ASSERT_EQ(whole[i], split[i]) << name << " point " << i;
      ASSERT_EQ(gw[i], gs[i]) << name << " point " << i;
    }
  }
}

}  // namespace
}  // namespace motionopt

// vdb_far_field "coarse": a second, coarse level set between the band and the exact field.
namespace motionopt {
namespace {

Terrain structure_terrain(const std::string& name) {
  Terrain t;
  const StructureOptions o;
  t.mesh = name == "ledge"    ? overhang_ledge_mesh(o)
           : name == "tunnel" ? tunnel_mesh(o)
                              : bridge_mesh(o);
  t.mesh.source = name;
  t.source = name;
  return t;
}

// The library's vdb defaults (5 cm band grid, 0.2 m coarse grid) with the far field named.
SdfOptions default_vdb(const std::string& far_field) {
  SdfOptions o;
  o.backend = "vdb";
  o.vdb_far_field = far_field;
  return o;
}

Eigen::Vector3d lowest_vertex(const TriangleMesh& mesh) {
  Eigen::Vector3d lo = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v);
  return lo;
}

struct Box3 {
  Eigen::Vector3d lo, hi;
};
Box3 bounds(const TriangleMesh& mesh, double margin) {
  Box3 b{mesh.vertices[0], mesh.vertices[0]};
  for (const Eigen::Vector3d& v : mesh.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  b.lo.array() -= margin;
  b.hi.array() += margin;
  return b;
}

TEST(MakeSignedDistance, VdbFarFieldDefaultsToExact) {
  EXPECT_EQ(SdfOptions{}.vdb_far_field, "exact");
  // Beyond the band the default vdb is the exact field, bit for bit.
  const Terrain ledge = structure_terrain("ledge");
  const auto vdb = make_signed_distance(ledge, default_vdb("exact"));
  const EmbreeSignedDistance exact(ledge.mesh);
  const Eigen::Vector3d p(0.3, 0.2, 2.0);  // 0.8 m above the ledge's top
  double v, ve;
  Eigen::Vector3d g, ge;
  vdb->query(&p, 1, &v, &g);
  exact.query(&p, 1, &ve, &ge);
  EXPECT_EQ(v, ve);
  EXPECT_EQ(g, ge);
}

// Points 0.2-1.8 m from the surface (what whole-body points see) on the three overhanging
// structures: the coarse grid's error against the exact distance.
TEST(MakeSignedDistance, CoarseVdbFarFieldStaysWithinACoarseVoxelOfTheExactDistance) {
  for (const std::string name : {"ledge", "tunnel", "bridge"}) {
    const Terrain terrain = structure_terrain(name);
    const auto coarse = make_signed_distance(terrain, default_vdb("coarse"));
    const EmbreeSignedDistance exact(terrain.mesh);
    const Box3 box = bounds(terrain.mesh, 1.9);
    std::vector<double> errors;
    for (const Eigen::Vector3d& p : testing::random_points(box.lo, box.hi, 6000, 31)) {
      const double e = exact.value(p);
      if (e < 0.2 || e > 1.8) continue;
      errors.push_back(std::abs(coarse->value(p) - e));
    }
    ASSERT_GT(errors.size(), 1500u) << name;
    std::sort(errors.begin(), errors.end());
    const double p95 = errors[errors.size() * 95 / 100], max = errors.back();
    std::printf(
        "coarse vdb far field, %s: %zu points 0.2-1.8 m out, error p95 %.4f m, max %.4f m\n",
        name.c_str(), errors.size(), p95, max);
    // Measured (0.2 m voxels): p95 ~0.01 m, max 0.06-0.10 m, the max where a stencil
    // straddles a ridge of the distance (a medial surface, e.g. under the deck). Bounds with
    // ~2x and ~1.5x room: a tenth of a coarse voxel for the p95, three quarters for the max.
    EXPECT_LE(p95, 0.1 * SdfOptions{}.vdb_far_voxel_size) << name;
    EXPECT_LE(max, 0.75 * SdfOptions{}.vdb_far_voxel_size) << name;
  }
}

TEST(MakeSignedDistance, CoarseVdbFarFieldGradientIsTheGradientOfItsInterpolant) {
  const Terrain terrain = structure_terrain("bridge");
  const auto coarse = make_signed_distance(terrain, default_vdb("coarse"));
  const EmbreeSignedDistance exact(terrain.mesh);
  const Eigen::Vector3d origin = lowest_vertex(terrain.mesh);
  const double h = SdfOptions{}.vdb_far_voxel_size, step = 1e-6;
  const Box3 box = bounds(terrain.mesh, 1.0);
  std::vector<double> angles;
  for (const Eigen::Vector3d& p : testing::random_points(box.lo, box.hi, 4000, 32)) {
    // The coarse grid's own reach: past the band grid's (0.15 m plus a stencil), inside its
    // own trusted 1.3 m less a stencil diagonal; and off its voxel faces (the gradient jumps).
    const double e = exact.value(p);
    if (e < 0.35 || e > 0.9) continue;
    const Eigen::Vector3d t = (p - origin) / h;
    const Eigen::Vector3d frac = t - t.array().floor().matrix();
    if ((frac.array() < 1e-3).any() || (frac.array() > 1 - 1e-3).any()) continue;
    double v;
    Eigen::Vector3d g;
    coarse->query(&p, 1, &v, &g);
    const Eigen::Vector3d fd = testing::central_difference_3d(
        [&](const Eigen::Vector3d& x) { return coarse->value(x); }, p, step);
    EXPECT_NEAR((g - fd).norm(), 0.0, 1e-6) << p.transpose();
    double ve;
    Eigen::Vector3d ge;
    exact.query(&p, 1, &ve, &ge);
    angles.push_back(std::acos(std::clamp(g.normalized().dot(ge), -1.0, 1.0)) * 180 / M_PI);
  }
  ASSERT_GT(angles.size(), 500u);
  std::sort(angles.begin(), angles.end());
  const double p50 = angles[angles.size() / 2], p90 = angles[angles.size() * 9 / 10];
  std::printf("coarse vdb far field gradient vs exact on the bridge: angle p50 %.2f, p90 %.2f, "
              "max %.2f deg\n",
              p50, p90, angles.back());
  // Measured p50 1.3, p90 7 deg; the max (~120 deg) sits on medial surfaces, where the
  // exact gradient flips and an interpolant cannot follow.
  EXPECT_LT(p50, 3.0);
}

TEST(MakeSignedDistance, BeyondTheCoarseBandTheExactFarFieldAnswers) {
  const Terrain terrain = structure_terrain("tunnel");
  const auto coarse = make_signed_distance(terrain, default_vdb("coarse"));
  const EmbreeSignedDistance exact(terrain.mesh);
  const Box3 box = bounds(terrain.mesh, 3.5);
  int beyond = 0;
  for (const Eigen::Vector3d& p : testing::random_points(box.lo, box.hi, 3000, 33)) {
    double v, ve;
    Eigen::Vector3d g, ge;
    exact.query(&p, 1, &ve, &ge);
    // Past the coarse band plus a stencil diagonal: no grid corner is trusted.
    if (ve < SdfOptions{}.vdb_far_exterior_band + 0.35) continue;
    coarse->query(&p, 1, &v, &g);
    EXPECT_EQ(v, ve) << p.transpose();
    EXPECT_EQ(g, ge) << p.transpose();
    ++beyond;
  }
  EXPECT_GT(beyond, 300);
}

TEST(MakeSignedDistance, CoarseVdbFarFieldCountsItsGridAndCachesItBesideTheBand) {
  const std::filesystem::path dir = std::filesystem::path(MOTIONOPT_BINARY_DIR) /
                                    ("test-factory-coarse-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Terrain terrain = structure_terrain("ledge");
  SdfOptions o = default_vdb("coarse");
  o.cache_dir = dir.string();
  const auto built = make_signed_distance(terrain, o);
  const auto exact_far = make_signed_distance(terrain, default_vdb("exact"));
  EXPECT_GT(built->memory_bytes(), exact_far->memory_bytes());
  const auto files = std::distance(std::filesystem::directory_iterator(dir),
                                   std::filesystem::directory_iterator());
  EXPECT_EQ(files, 2);  // band grid and coarse grid, each keyed by its own settings
  const auto cached = make_signed_distance(terrain, o);
  SdfOptions wider = o;
  wider.vdb_far_exterior_band = 2.4;
  make_signed_distance(terrain, wider);  // only the coarse grid changes: one more file
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            3);
  const Box3 box = bounds(terrain.mesh, 1.6);
  for (const Eigen::Vector3d& p : testing::random_points(box.lo, box.hi, 500, 34)) {
    double v1, v2;
    Eigen::Vector3d g1, g2;
    built->query(&p, 1, &v1, &g1);
    cached->query(&p, 1, &v2, &g2);
    EXPECT_EQ(v1, v2);
    EXPECT_EQ(g1, g2);
  }
  std::filesystem::remove_all(dir);
}

TEST(MakeSignedDistance, ValidatesTheVdbFarFieldOptions) {
  const Terrain terrain = box_terrain();
  SdfOptions o = backend("vdb");
  o.vdb_far_field = "rough";
  std::string what = error_of(terrain, o);
  EXPECT_NE(what.find("vdb_far_field"), std::string::npos) << what;
  EXPECT_NE(what.find("\"exact\" or \"coarse\""), std::string::npos) << what;
  EXPECT_NE(what.find("rough"), std::string::npos) << what;

  o = backend("vdb");
  o.vdb_far_field = "coarse";
  o.vdb_far_voxel_size = 0.5 * o.voxel_size;
  what = error_of(terrain, o);
  EXPECT_NE(what.find("vdb_far_voxel_size"), std::string::npos) << what;
  EXPECT_NE(what.find(">= voxel_size"), std::string::npos) << what;

  o = backend("vdb");
  o.vdb_far_field = "coarse";
  o.vdb_far_exterior_band = 0.5 * o.exterior_band;
  what = error_of(terrain, o);
  EXPECT_NE(what.find("vdb_far_exterior_band"), std::string::npos) << what;
  EXPECT_NE(what.find(">= exterior_band"), std::string::npos) << what;

  o = backend("vdb");
  o.vdb_far_field = "coarse";
  o.vdb_far_exterior_band = 2.0 * o.vdb_far_voxel_size;  // under 3 coarse voxels
  what = error_of(terrain, o);
  EXPECT_NE(what.find("vdb_far_exterior_band"), std::string::npos) << what;

  // The far-field options of other backends are not read; "exact" ignores the coarse ones.
  o = backend("embree");
  o.vdb_far_field = "rough";
  EXPECT_EQ(error_of(terrain, o), "");
  o = backend("vdb");
  o.vdb_far_voxel_size = -1.0;
  EXPECT_EQ(error_of(terrain, o), "");
}

}  // namespace
}  // namespace motionopt
