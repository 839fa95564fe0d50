#include "geometry/sdf_factory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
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

  Terrain open = box_terrain();
  open.mesh.triangles.pop_back();
  for (const std::string name : {"vdb", "mesh-exact", "embree"}) {
    what = error_of(open, backend(name));
    EXPECT_NE(what.find(name), std::string::npos) << what;
    EXPECT_NE(what.find("closed"), std::string::npos) << what;
  }
  what = error_of(box_terrain(), backend("octree"));
  EXPECT_NE(what.find("octree"), std::string::npos) << what;
  EXPECT_NE(what.find("embree"), std::string::npos) << what;  // lists the valid names
  EXPECT_NE(error_of(Terrain{}, backend("embree")), "");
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
  for (const std::string name : {"heightfield", "vdb", "mesh-exact", "embree"}) {
    const auto sdf = make_signed_distance(stairs, backend(name));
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
