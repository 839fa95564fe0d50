#include "geometry/embree/embree_mesh_query.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

using testing::random_points;

// Brute-force closest point over all triangles, sampling each triangle densely in
// barycentric coordinates (independent of Ericson's region logic).
double sampled_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double best = 1e300;
  const int n = 200;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      best = std::min(best, (p - (a + u * (b - a) + v * (c - a))).norm());
    }
  return best;
}

TEST(ClosestPointOnTriangle, MatchesDenseSamplingAndReportsTheRightFeature) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0.2, 0.9, 0.1);
  for (const Eigen::Vector3d& p :
       random_points(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(2, 2, 1), 200, 7)) {
    const ClosestPointOnMesh r = closest_point_on_triangle(p, a, b, c);
    const double sampled = sampled_triangle_distance(p, a, b, c);
    EXPECT_LE(std::sqrt(r.squared_distance), sampled + 1e-12);
    EXPECT_NEAR(std::sqrt(r.squared_distance), sampled, 1e-2);
    // The point lies on the reported feature.
    if (r.feature == TriangleFeature::kVertex) {
      const Eigen::Vector3d v[3] = {a, b, c};
      EXPECT_NEAR((r.point - v[r.feature_index]).norm(), 0.0, 1e-12);
    } else if (r.feature == TriangleFeature::kEdge) {
      const Eigen::Vector3d v[3] = {a, b, c};
      const Eigen::Vector3d e0 = v[r.feature_index], e1 = v[(r.feature_index + 1) % 3];
      EXPECT_NEAR((r.point - e0).cross(e1 - e0).norm(), 0.0, 1e-12);
    } else {
      // Face region: p - c is along the normal.
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      EXPECT_NEAR((p - r.point).cross(n).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ClosestPointOnTriangle, DegenerateTriangleFallsBackToItsEdges) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  const ClosestPointOnMesh r = closest_point_on_triangle(Eigen::Vector3d(1.5, 1, 0), a, b, c);
  EXPECT_NEAR(r.squared_distance, 1.0, 1e-15);
  EXPECT_TRUE(r.point.allFinite());
}

TEST(EmbreeMeshQuery, ClosestPointEqualsBruteForceFarFromTheOrigin) {
  // 1000 m away from the origin float32 has 6e-5 m steps; the local origin and the double
  // refinement keep the answer exact.
  const Eigen::Vector3d offset(1000.0, -2000.0, 50.0);
  const TriangleMesh mesh = testing::icosphere_mesh(offset + Eigen::Vector3d(0.3, 0.1, 0), 1.0, 2);
  const EmbreeMeshQuery query(mesh);
  for (const Eigen::Vector3d& p : random_points(offset - Eigen::Vector3d(2, 2, 2),
                                                offset + Eigen::Vector3d(2, 2, 2), 300, 3)) {
    const ClosestPointOnMesh r = query.closest_point(p);
    double best = 1e300;
    int best_t = -1;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3i& f = mesh.triangles[t];
      const double d = closest_point_on_triangle(p, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                 mesh.vertices[f[2]])
                           .squared_distance;
      if (d < best) best = d, best_t = static_cast<int>(t);
    }
    ASSERT_GE(r.triangle, 0);
    EXPECT_NEAR(std::sqrt(r.squared_distance), std::sqrt(best), 1e-9);
    EXPECT_NEAR((r.point - p).norm(), std::sqrt(r.squared_distance), 1e-9);
    (void)best_t;
  }
}

// distances_near gathers the triangles near a cluster of points once, then measures each point
// against them: the same distances as closest_point, capped.
TEST(EmbreeMeshQuery, DistancesNearEqualClosestPointCapped) {
  // Overlapping boxes and a sphere: many small triangles near some clusters, few near others.
  TriangleMesh mesh = testing::icosphere_mesh(Eigen::Vector3d(0.5, 0.4, 0.3), 0.35, 4);
  testing::append_box(mesh, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0.8, 0.2));
  testing::append_box(mesh, Eigen::Vector3d(0.6, 0.1, -0.1), Eigen::Vector3d(0.9, 0.3, 0.7));
  const EmbreeMeshQuery query(mesh);
  int capped = 0, measured = 0;
  for (int cluster = 0; cluster < 40; ++cluster) {
    const Eigen::Vector3d corner = random_points(
        Eigen::Vector3d(-0.4, -0.4, -0.4), Eigen::Vector3d(1.2, 1.1, 0.9), 1, 100 + cluster)[0];
    // A grid leaf's worth of points (8 x 8 x 8 at 2 cm) and a few stray ones.
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 512; ++i)
      points.push_back(corner + 0.02 * Eigen::Vector3d(i >> 6, (i >> 3) & 7, i & 7));
    for (const Eigen::Vector3d& p : random_points(corner, corner.array() + 0.3, 20, cluster))
      points.push_back(p);
    const double cap = cluster % 2 ? 0.2 : std::numeric_limits<double>::infinity();
    std::vector<double> distances(points.size(), -1.0);
    query.distances_near(points.data(), points.size(), cap, distances.data());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double expected =
          std::min(std::sqrt(query.closest_point(points[i]).squared_distance), cap);
      ASSERT_EQ(distances[i], expected) << "cluster " << cluster << ", point " << i;
      (expected == cap ? capped : measured) += 1;
    }
  }
  EXPECT_GT(capped, 1000);
  EXPECT_GT(measured, 5000);
}

TEST(EmbreeMeshQuery, MaxDistanceLimitsTheSearch) {
  const TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const EmbreeMeshQuery query(mesh);
  EXPECT_EQ(query.closest_point(Eigen::Vector3d(0.5, 0.5, 3.0), 1.0).triangle, -1);
  const ClosestPointOnMesh r = query.closest_point(Eigen::Vector3d(0.5, 0.5, 3.0), 2.5);
  ASSERT_GE(r.triangle, 0);
  EXPECT_NEAR(r.squared_distance, 4.0, 1e-12);
}

TEST(EmbreeMeshQuery, CastRayHitsTheFirstSurfaceAndCanSkipDownFacingOnes) {
  const TriangleMesh mesh = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.5));
  const EmbreeMeshQuery query(mesh);
  const auto down = query.cast_ray(Eigen::Vector3d(0.3, 0.6, 2.0), Eigen::Vector3d(0, 0, -3));
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(down->point.z(), 0.5, 1e-12);
  EXPECT_NEAR(down->point.x(), 0.3, 1e-12);
  EXPECT_NEAR(down->distance, 1.5, 1e-12);
  // From below the box, going up: the bottom (facing down) is skipped when asked.
  const Eigen::Vector3d below(0.3, 0.6, -1.0), up(0, 0, 1);
  ASSERT_TRUE(query.cast_ray(below, up).has_value());
  EXPECT_NEAR(query.cast_ray(below, up)->point.z(), 0.0, 1e-12);
  const auto skipped = query.cast_ray(below, up, /*up_facing_only=*/true);
  ASSERT_TRUE(skipped.has_value());
  EXPECT_NEAR(skipped->point.z(), 0.5, 1e-12);
  EXPECT_FALSE(query.cast_ray(Eigen::Vector3d(3, 3, 2), Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(EmbreeMeshQuery, RejectsEmptyMeshesAndBadIndices) {
  EXPECT_THROW(EmbreeMeshQuery(TriangleMesh{}), std::invalid_argument);
  TriangleMesh bad = testing::box_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  bad.triangles[3][1] = 99;
  try {
    EmbreeMeshQuery q(bad);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
}

TEST(EmbreeMeshQuery, ReportsMemory) {
  const EmbreeMeshQuery query(testing::icosphere_mesh(Eigen::Vector3d::Zero(), 1.0, 3));
  EXPECT_GT(query.memory_bytes(), 1280 * sizeof(Eigen::Vector3i));
}

}  // namespace
}  // namespace motionopt
