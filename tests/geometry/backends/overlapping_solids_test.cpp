// Every mesh backend on a level of overlapping closed solids (tests/common/overlapping_solids.h)
// against the exact union: signs at random points off the surface, and outside, the exact
// backends within 1e-9 m of the minimum of the solids' exact distances.
#include "tests/common/overlapping_solids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "geometry/embree/embree_signed_distance.h"
#include "geometry/sdf_factory.h"
#include "geometry/vdb/vdb_signed_distance.h"
#include "tests/common/temp_dir.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

struct Counts {
  int points = 0, inside = 0, wrong = 0;
  double outside_max = 0.0;
};

Counts compare(const SignedDistance& sdf, const testing::OverlappingSolidsScene& scene, int count,
               double min_distance, std::uint64_t seed) {
  Counts c;
  const Eigen::Vector3d hi = scene.hi + Eigen::Vector3d(0, 0, 0.5);
  for (const Eigen::Vector3d& p : testing::random_points(scene.lo, hi, 3 * count, seed)) {
    const double exact = scene.signed_distance(p);
    if (std::abs(exact) <= min_distance) continue;
    const double v = sdf.value(p);
    ++c.points;
    c.inside += exact < 0;
    c.wrong += (v < 0) != (exact < 0);
    if (exact > 0) c.outside_max = std::max(c.outside_max, std::abs(v - exact));
    if (c.points == count) break;
  }
  std::printf("%-10s %d points (%d inside): %d wrong signs, outside |error| max %.2e m\n",
              sdf.name().c_str(), c.points, c.inside, c.wrong, c.outside_max);
  return c;
}

Terrain scene_terrain(const testing::OverlappingSolidsScene& scene) {
  Terrain t;
  t.mesh = scene.mesh;
  t.source = scene.mesh.source;
  return t;
}

TEST(OverlappingSolids, ExactBackendsSignEveryPointAndMatchTheUnionOutside) {
  const testing::OverlappingSolidsScene scene = testing::overlapping_solids_scene(12.0, 100, 7);
  const Terrain terrain = scene_terrain(scene);
  for (const std::string backend : {"embree", "mesh-exact"}) {
    SdfOptions o;
    o.backend = backend;
    const auto sdf = make_signed_distance(terrain, o);
    const Counts c = compare(*sdf, scene, 4000, 1e-3, 21);
    EXPECT_GT(c.inside, 400);
    EXPECT_EQ(c.wrong, 0) << backend;
    EXPECT_LT(c.outside_max, 1e-9) << backend;
  }
}

// Inside one solid but near another's buried face, the depth is the union's: the distance to
// its boundary, not to the buried face.
TEST(OverlappingSolids, DepthsInsideOverlapsIgnoreBuriedFaces) {
  TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2));
  testing::append_box(mesh, Eigen::Vector3d(0.9, 0.5, 0.5), Eigen::Vector3d(1.1, 1.5, 3));
  Terrain terrain;
  terrain.mesh = mesh;
  const Eigen::Vector3d p(1.15, 1.0, 1.0);  // 5 cm from the second box's buried face
  for (const std::string backend : {"embree", "mesh-exact"}) {
    SdfOptions o;
    o.backend = backend;
    EXPECT_NEAR(make_signed_distance(terrain, o)->value(p), -0.85, 1e-12) << backend;
  }
}

// vdb on a smaller level (a unit test's time): signs right farther than a voxel from the
// surface, values within a voxel of the exact union outside.
TEST(OverlappingSolids, VdbSignsTheUnion) {
  const testing::OverlappingSolidsScene scene = testing::overlapping_solids_scene(5.0, 16, 3);
  SdfOptions o;
  o.backend = "vdb";
  o.voxel_size = 0.02;
  o.exterior_band = 0.1;
  o.interior_band = 0.06;
  const auto sdf = make_signed_distance(scene_terrain(scene), o);
  const Counts c = compare(*sdf, scene, 3000, o.voxel_size, 22);
  EXPECT_GT(c.inside, 100);
  EXPECT_EQ(c.wrong, 0);
  EXPECT_LE(c.outside_max, o.voxel_size);
}

// vdb on one mesh of overlapping closed components fills its grid from the union surface's
// exact SDF: inside an overlap the depth is the union's (as embree's), not the depth of the
// deeper single box (0.1 here).
TEST(OverlappingSolids, VdbDepthsInsideOverlapsAreTheUnions) {
  TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2));
  testing::append_box(mesh, Eigen::Vector3d(0.9, 0.5, 0.5), Eigen::Vector3d(1.1, 1.5, 3));
  Terrain terrain;
  terrain.mesh = mesh;
  SdfOptions o;
  o.backend = "vdb";
  o.voxel_size = 0.02;
  o.exterior_band = 0.1;
  o.interior_band = 0.3;
  const auto vdb = make_signed_distance(terrain, o);
  const Eigen::Vector3d p(1.0, 1.0, 1.9);  // in both boxes; the union's top is 0.14 m away
  EXPECT_NEAR(vdb->value(p), -std::sqrt(0.02), o.voxel_size);
  o.backend = "embree";
  EXPECT_NEAR(make_signed_distance(terrain, o)->value(p), -std::sqrt(0.02), 1e-12);
}

// The filled grid of a mesh's components is cached by the mesh's content and read back; it
// never shares a file with the meshToVolume grid of the same union surface.
TEST(OverlappingSolids, VdbGridOfComponentsIsCachedAndReadBack) {
  const testing::OverlappingSolidsScene scene = testing::overlapping_solids_scene(3.0, 6, 5);
  SdfOptions o;
  o.backend = "vdb";
  o.voxel_size = 0.04;
  o.cache_dir = testing::fresh_temp_dir("vdb_components_cache");
  const auto first = make_signed_distance(scene_terrain(scene), o);
  const auto* first_vdb = dynamic_cast<const VdbSignedDistance*>(first.get());
  ASSERT_NE(first_vdb, nullptr);
  EXPECT_FALSE(first_vdb->loaded_from_cache());
  ASSERT_TRUE(std::filesystem::exists(first_vdb->cache_file()));
  const auto second = make_signed_distance(scene_terrain(scene), o);
  const auto* second_vdb = dynamic_cast<const VdbSignedDistance*>(second.get());
  ASSERT_NE(second_vdb, nullptr);
  EXPECT_TRUE(second_vdb->loaded_from_cache());
  EXPECT_EQ(second_vdb->cache_file(), first_vdb->cache_file());
  const Eigen::Vector3d hi = scene.hi + Eigen::Vector3d(0, 0, 0.3);
  for (const Eigen::Vector3d& p : testing::random_points(scene.lo, hi, 500, 23))
    EXPECT_EQ(first->value(p), second->value(p));
  const EmbreeSignedDistance embree(scene.mesh);
  const VdbSignedDistance mesh_to_volume(embree.solid().surface, o, nullptr);
  EXPECT_NE(mesh_to_volume.cache_file(), first_vdb->cache_file());
  // A moved vertex is another mesh.
  Terrain moved = scene_terrain(scene);
  moved.mesh.vertices[3].z() += 0.01;
  const auto third = make_signed_distance(moved, o);
  EXPECT_FALSE(dynamic_cast<const VdbSignedDistance&>(*third).loaded_from_cache());
  std::filesystem::remove_all(o.cache_dir);
}

}  // namespace
}  // namespace motionopt
