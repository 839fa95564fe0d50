// This program links the factory but not the vdb backend: OpenVDB must come in only when a
// terrain asks for "vdb" (geometry/vdb/vdb_backend.h says why).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"

namespace motionopt {
namespace {

bool mapped(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(library) != std::string::npos) return true;
  return false;
}

TEST(VdbModule, OpenVdbIsLoadedOnlyWhenATerrainAsksForVdb) {
  Terrain stairs;
  stairs.heightfield =
      stairs_heightfield(HeightfieldGrid{12, 10, 0.1, Eigen::Vector2d(0, 0)}, 0.15, 3);
  stairs.source = "test stairs";
  SdfOptions options;
  options.voxel_size = 0.02;
  options.exterior_band = 0.1;
  options.interior_band = 0.06;
  ASSERT_FALSE(mapped("libopenvdb")) << "linked at start-up";
  options.backend = "heightfield";
  const auto exact = make_signed_distance(stairs, options);
  EXPECT_FALSE(mapped("libopenvdb"));
  EXPECT_FALSE(mapped("libmotionopt_vdb"));

  options.backend = "vdb";
  const auto grid = make_signed_distance(stairs, options);
  EXPECT_TRUE(mapped("libmotionopt_vdb"));
  EXPECT_TRUE(mapped("libopenvdb"));
  EXPECT_EQ(grid->name(), "vdb");
  ASSERT_NE(grid->distance_bound(), nullptr);
  // Near the surface the grid agrees with the exact SDF within its voxel.
  int compared = 0;
  for (double z = -0.05; z < 0.6; z += 0.01) {
    const Eigen::Vector3d p(0.33, 0.52, z);
    double v = 0.0, e = 0.0;
    grid->query(&p, 1, &v, nullptr);
    exact->query(&p, 1, &e, nullptr);
    EXPECT_NEAR(v, e, options.voxel_size) << z;
    ++compared;
  }
  EXPECT_GT(compared, 50);
  // Its errors still reach the caller as the backend's own.
  options.voxel_size = 0.0;
  EXPECT_THROW(make_signed_distance(stairs, options), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
