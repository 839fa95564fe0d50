#include "geometry/surface_projection.h"

#include <gtest/gtest.h>

#include <thread>

#include "geometry/heightfield_mesh.h"
#include "geometry/heightfield_sdf.h"
#include "geometry/procedural_terrain.h"
#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

TEST(SurfaceProjector, ClosestPointIsOnTheSurfaceAndAtTheExactDistance) {
  const Eigen::Vector3d lo(0, 0, -1), hi(2, 2, 0.5);
  const SurfaceProjector projector(testing::box_mesh(lo, hi));
  for (const Eigen::Vector3d& p :
       testing::random_points(Eigen::Vector3d(-1, -1, -2), Eigen::Vector3d(3, 3, 1.5), 500, 1)) {
    const Eigen::Vector3d c = projector.closest_point(p);
    EXPECT_NEAR(testing::box_sdf(lo, hi, c), 0.0, 1e-12);
    EXPECT_NEAR((p - c).norm(), std::abs(testing::box_sdf(lo, hi, p)), 1e-12);
  }
}

TEST(SurfaceProjector, ClosestPointOfANonFinitePointIsNaN) {
  const SurfaceProjector projector(
      testing::box_mesh(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(2, 2, 0.5)));
  const Eigen::Vector3d c = projector.closest_point(Eigen::Vector3d(1.0, std::nan(""), 0.0));
  EXPECT_TRUE(c.array().isNaN().all()) << c.transpose();
}

TEST(SurfaceProjector, DropsToTheGroundBelow) {
  // The L prism: a step at z = 1 for x in [1, 2], a tower to z = 2 for x in [0, 1].
  const SurfaceProjector projector(testing::l_prism_mesh());
  auto hit = projector.drop_to_ground(Eigen::Vector3d(1.5, 0.5, 3.0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR((*hit - Eigen::Vector3d(1.5, 0.5, 1.0)).norm(), 0.0, 1e-12);
  hit = projector.drop_to_ground(Eigen::Vector3d(0.25, 0.75, 2.5));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR((*hit - Eigen::Vector3d(0.25, 0.75, 2.0)).norm(), 0.0, 1e-12);
  // Nothing below a point beside the terrain.
  EXPECT_FALSE(projector.drop_to_ground(Eigen::Vector3d(2.5, 0.5, 3.0)).has_value());
  // From inside the solid the floor (facing down) is not ground.
  EXPECT_FALSE(projector.drop_to_ground(Eigen::Vector3d(1.5, 0.5, 0.5)).has_value());
}

TEST(SurfaceProjector, ConcurrentQueriesAgreeWithSequentialOnes) {
  const SurfaceProjector projector(testing::icosphere_mesh(Eigen::Vector3d::Zero(), 1.0, 3));
  const auto points =
      testing::random_points(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2), 2000, 4);
  std::vector<Eigen::Vector3d> sequential, threaded(points.size());
  for (const auto& p : points) sequential.push_back(projector.closest_point(p));
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = t; i < points.size(); i += 3)
        threaded[i] = projector.closest_point(points[i]);
    });
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(sequential[i], threaded[i]);
}

}  // namespace
}  // namespace motionopt

namespace motionopt {
namespace {

TEST(SurfaceProjector, OnAHeightfieldMeshMatchesTheHeightfield) {
  const Heightfield hf = boxes_heightfield(HeightfieldGrid{16, 12, 0.2, Eigen::Vector2d(-1.0, 0.5)},
                                           8, 0.1, 0.8, 4, 3);
  const SurfaceProjector projector(heightfield_to_mesh(hf, 1.0));
  const HeightfieldSignedDistance exact(hf);
  for (int i = 0; i < hf.nx; ++i)
    for (int j = 0; j < hf.ny; ++j) {
      // Off the cell centre (centres of neighbours share edges with walls).
      const Eigen::Vector3d above(hf.min_point.x() + i * hf.dx + 0.03,
                                  hf.min_point.y() + j * hf.dx - 0.02, 2.0);
      const auto hit = projector.drop_to_ground(above);
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->z(), hf.height(i, j), 1e-12);
    }
  for (const Eigen::Vector3d& p : testing::random_points(Eigen::Vector3d(-1.1, 0.4, -0.2),
                                                         Eigen::Vector3d(2.1, 2.7, 1.5), 500, 8)) {
    const HeightfieldSdfSample s = exact.sample(p);
    if (s.value < -0.4) continue;  // the mesh's floor is 1 m below the lowest cell
    EXPECT_NEAR((projector.closest_point(p) - p).norm(), std::abs(s.value), 1e-12) << p.transpose();
  }
}

}  // namespace
}  // namespace motionopt
