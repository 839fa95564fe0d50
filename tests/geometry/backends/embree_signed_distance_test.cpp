#include "geometry/embree/embree_signed_distance.h"

#include <gtest/gtest.h>

#include <thread>

#include "geometry/embree/embree_mesh_query.h"
#include "tests/common/finite_difference.h"
#include "tests/geometry/backends/backend_test_meshes.h"
#include "tests/geometry/backends/sdf_contract.h"

namespace motionopt {
namespace {

using testing::random_points;

const Eigen::Vector3d kLo(-0.5, 0.2, 0.0), kHi(1.5, 1.0, 0.7);

TEST(EmbreeSignedDistance, EqualsTheExactBoxDistanceInsideAndOutside) {
  const EmbreeSignedDistance sdf(testing::box_mesh(kLo, kHi));
  const auto points = random_points(kLo.array() - 1.0, kHi.array() + 1.0, 2000, 11);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> gradients(points.size());
  sdf.query(points.data(), points.size(), values.data(), gradients.data());
  int inside = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d g;
    const double exact = testing::box_sdf(kLo, kHi, points[i], &g);
    inside += exact < 0.0;
    EXPECT_NEAR(values[i], exact, 1e-12) << points[i].transpose();
    EXPECT_NEAR((gradients[i] - g).norm(), 0.0, 1e-9) << points[i].transpose();
  }
  EXPECT_GT(inside, 50);  // the sample covers the interior too
}

TEST(EmbreeSignedDistance, GradientMatchesCentralDifferences) {
  const EmbreeSignedDistance sdf(testing::l_prism_mesh());
  const double h = 1e-6;
  int checked = 0;
  for (const Eigen::Vector3d& p :
       random_points(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(3, 2, 3), 500, 5)) {
    double v;
    Eigen::Vector3d g;
    sdf.query(&p, 1, &v, &g);
    const Eigen::Vector3d fd = testing::central_difference_3d(
        [&](const Eigen::Vector3d& x) { return sdf.value(x); }, p, h);
    // Skip the medial axis and the surface, where phi has a kink.
    if (std::abs(fd.norm() - 1.0) > 1e-4 || std::abs(v) < 1e-3) continue;
    ++checked;
    EXPECT_NEAR((g - fd).norm(), 0.0, 1e-5) << p.transpose();
  }
  EXPECT_GT(checked, 400);
}

TEST(EmbreeSignedDistance, SignsTheConcaveEdgeOfAnLPrism) {
  const EmbreeSignedDistance sdf(testing::l_prism_mesh());
  // Just outside the concave edge (1, y, 1), on its bisector (two faces 0.1 away), and
  // just inside (the air quadrant x > 1, z > 1 is sqrt(0.02) away).
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1.1, 0.5, 1.1)), 0.1, 1e-12);
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(0.9, 0.5, 0.9)), -std::sqrt(0.02), 1e-12);
  // Convex vertex (2, 0, 1) region, outside.
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(2.1, -0.1, 1.1)), std::sqrt(0.03), 1e-12);
}

TEST(EmbreeSignedDistance, SignsAnEdgeSharedByFourTriangles) {
  // Boxes [0,1]^2 x [0,1] and [1,2]^2 x [0,1] meet along x = y = 1.
  const EmbreeSignedDistance sdf(testing::edge_touching_boxes_mesh());
  const double e = 0.05;
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 - e, 1 - e, 0.5)), -e, 1e-12);  // in box 1
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 + e, 1 + e, 0.5)), -e, 1e-12);  // in box 2
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 + e, 1 - e, 0.5)), e, 1e-12);   // air
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 - e, 1 + e, 0.5)), e, 1e-12);   // air
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 + 2 * e, 1 - e, 0.5)), e, 1e-12);
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(1 + e, 1 - 2 * e, 0.5)), e, 1e-12);
}

TEST(EmbreeSignedDistance, DeterministicAcrossBatchesAndThreads) {
  const EmbreeSignedDistance sdf(testing::icosphere_mesh(Eigen::Vector3d(0.1, 0, 0), 1.0, 3));
  const auto points = random_points(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2), 4000, 9);
  std::vector<double> batch(points.size()), threaded(points.size());
  std::vector<Eigen::Vector3d> gb(points.size()), gt(points.size());
  sdf.query(points.data(), points.size(), batch.data(), gb.data());
  std::vector<std::thread> threads;
  const size_t chunk = 97;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t begin = t * chunk; begin < points.size(); begin += 4 * chunk) {
        const size_t n = std::min(chunk, points.size() - begin);
        sdf.query(points.data() + begin, n, threaded.data() + begin, gt.data() + begin);
      }
    });
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(batch[i], threaded[i]);
    EXPECT_EQ(gb[i], gt[i]);
    EXPECT_EQ(batch[i], sdf.value(points[i]));
  }
}

// Hints (the closest triangle found before) only bound the search: values and gradients
// equal query()'s for no hint, the right one, a far one and an invalid one, and each hint
// comes back as the point's closest triangle, so a second pass changes nothing either.
TEST(EmbreeSignedDistance, HintsChangeNoBitAndComeBackAsTheClosestTriangle) {
  const TriangleMesh mesh = testing::icosphere_mesh(Eigen::Vector3d(0.1, 0, 0), 1.0, 3);
  const EmbreeSignedDistance sdf(mesh);
  const auto points = random_points(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2), 2000, 4);
  std::vector<double> plain(points.size()), hinted(points.size());
  std::vector<Eigen::Vector3d> gp(points.size()), gh(points.size());
  sdf.query(points.data(), points.size(), plain.data(), gp.data());
  const int triangles = static_cast<int>(sdf.solid().surface.triangles.size());
  std::vector<int> hints(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int kinds[] = {-1, static_cast<int>((i * 7919) % triangles), triangles + 5, -7};
    hints[i] = kinds[i % 4];
  }
  for (int pass = 0; pass < 2; ++pass) {
    sdf.query_with_hints(points.data(), points.size(), hinted.data(), gh.data(), hints.data());
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(plain[i], hinted[i]) << "pass " << pass << " point " << i;
      EXPECT_EQ(gp[i], gh[i]) << "pass " << pass << " point " << i;
      ASSERT_GE(hints[i], 0);
      ASSERT_LT(hints[i], triangles);
      const Eigen::Vector3i& t = sdf.solid().surface.triangles[hints[i]];
      const auto& v = sdf.solid().surface.vertices;
      EXPECT_NEAR(
          std::sqrt(
              closest_point_on_triangle(points[i], v[t[0]], v[t[1]], v[t[2]]).squared_distance),
          std::abs(plain[i]), 1e-12);
    }
  }
}

// Unsigned distances (no winding numbers) are |value| where the mesh bounds a closed solid;
// an open mesh, whose sign changes away from its faces too, has none.
TEST(EmbreeSignedDistance, UnsignedDistancesAreTheMagnitudesOnClosedSolidsOnly) {
  TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  testing::append_box(mesh, Eigen::Vector3d(0.5, 0.2, 0.3), Eigen::Vector3d(1.4, 0.6, 1.5));
  const EmbreeSignedDistance sdf(mesh);
  const std::vector<Eigen::Vector3d> points =
      random_points(Eigen::Vector3d(-0.3, -0.3, -0.3), Eigen::Vector3d(1.7, 1.3, 1.8), 400, 9);
  std::vector<double> values(points.size()), distances(points.size());
  sdf.query(points.data(), points.size(), values.data(), nullptr);
  ASSERT_TRUE(sdf.unsigned_distances(points.data(), points.size(), 0.3, distances.data()));
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_EQ(distances[i], std::min(std::abs(values[i]), 0.3)) << i;
  TriangleMesh open = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  open.triangles.pop_back();
  EXPECT_FALSE(
      EmbreeSignedDistance(open).unsigned_distances(points.data(), 1, 0.3, distances.data()));
}

TEST(EmbreeSignedDistance, NonFinitePointsGetNaN) {
  testing::expect_nan_at_non_finite_points(EmbreeSignedDistance(testing::box_mesh(kLo, kHi)),
                                           Eigen::Vector3d(0.5, 0.4, 0.3));
}

TEST(EmbreeSignedDistance, NameAndMemory) {
  const EmbreeSignedDistance sdf(testing::box_mesh(kLo, kHi));
  EXPECT_EQ(sdf.name(), "embree");
  EXPECT_GT(sdf.memory_bytes(), 12 * sizeof(Eigen::Vector3d));
}

}  // namespace
}  // namespace motionopt
