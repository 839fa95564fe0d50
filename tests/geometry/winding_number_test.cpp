#include "geometry/winding_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/geometry/backends/backend_test_meshes.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

TEST(WindingNumber, TriangleSolidAngleIsSignedByOrientation) {
  const Vector3d a(0, 0, 1), b(1, 0, 1), c(0, 1, 1);
  const double below = triangle_solid_angle(Vector3d::Zero(), a, b, c);
  EXPECT_GT(below, 0.0);  // the origin sees the back of a CCW-from-above triangle
  EXPECT_NEAR(triangle_solid_angle(Vector3d::Zero(), a, c, b), -below, 1e-15);
  // A cube's face seen from its centre spans a sixth of the sphere.
  const Vector3d p(0.5, 0.5, 0.5);
  const double square =
      triangle_solid_angle(p, Vector3d(0, 0, 1), Vector3d(1, 0, 1), Vector3d(1, 1, 1)) +
      triangle_solid_angle(p, Vector3d(0, 0, 1), Vector3d(1, 1, 1), Vector3d(0, 1, 1));
  EXPECT_NEAR(square, 4.0 * M_PI / 6.0, 1e-14);
}

TEST(WindingNumber, CubeIsOneInsideZeroOutside) {
  const TriangleMesh cube = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  const WindingNumber w(cube);
  EXPECT_NEAR(w.exact(Vector3d(0.3, 0.6, 0.5)), 1.0, 1e-14);
  EXPECT_NEAR(w.exact(Vector3d(1.3, 0.6, 0.5)), 0.0, 1e-14);
  EXPECT_NEAR(w(Vector3d(0.3, 0.6, 0.5)), 1.0, 1e-14);  // 12 triangles: one exact leaf
  EXPECT_TRUE(w.inside(Vector3d(0.999, 0.5, 0.5)));
  EXPECT_FALSE(w.inside(Vector3d(1.001, 0.5, 0.5)));
}

// The hierarchical evaluation against every triangle's exact solid angle, at points at
// least 1 mm from the surface of a 5120-triangle sphere.
TEST(WindingNumber, HierarchicalMatchesBruteForce) {
  const Vector3d centre(0.2, -0.1, 0.3);
  const TriangleMesh sphere = testing::icosphere_mesh(centre, 1.0, 4);
  const WindingNumber w(sphere);
  double max_error = 0.0, max_error_far = 0.0;
  int count = 0;
  for (const Vector3d& p :
       testing::random_points(centre.array() - 2.0, centre.array() + 2.0, 4000, 3)) {
    const double r = (p - centre).norm();
    if (std::abs(r - 1.0) < 0.02) continue;  // the facets lie up to 2 mm inside the sphere
    const double exact = w.exact(p), fast = w(p);
    max_error = std::max(max_error, std::abs(fast - exact));
    if (std::abs(r - 1.0) > 0.2) max_error_far = std::max(max_error_far, std::abs(fast - exact));
    EXPECT_NEAR(exact, r < 1.0 ? 1.0 : 0.0, 1e-9) << p.transpose();
    EXPECT_EQ(w.inside(p), r < 1.0) << p.transpose();
    ++count;
  }
  std::printf("hierarchical winding number, beta 2: max |error| %.2e (%.2e beyond 0.2 m), %d pts\n",
              max_error, max_error_far, count);
  EXPECT_LT(max_error, 1e-2);
  // A smaller beta is coarser, never wrong in sign here.
  const WindingNumber coarse(sphere, {}, 1.2);
  for (const Vector3d& p :
       testing::random_points(centre.array() - 2.0, centre.array() + 2.0, 500, 4)) {
    const double r = (p - centre).norm();
    if (std::abs(r - 1.0) > 0.02) {
      EXPECT_EQ(coarse.inside(p), r < 1.0);
    }
  }
  for (double beta : {3.0, 4.0}) {  // the accuracy parameter at work
    const WindingNumber wb(sphere, {}, beta);
    double e = 0;
    for (const Vector3d& p :
         testing::random_points(centre.array() - 2.0, centre.array() + 2.0, 2000, 5)) {
      if (std::abs((p - centre).norm() - 1.0) > 0.02)
        e = std::max(e, std::abs(wb(p) - wb.exact(p)));
    }
    std::printf("beta %.0f: max |error| %.2e\n", beta, e);
    EXPECT_LT(e, max_error);
  }
}

TEST(WindingNumber, OverlapsAndSelfIntersectionsCountTwiceDuplicatesHalf) {
  // Two overlapping boxes as two components: 2 where both hold the point.
  TriangleMesh two = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(2, 2, 2));
  testing::append_box(two, Vector3d(1, 1, 1), Vector3d(3, 3, 3));
  const WindingNumber w2(two);
  EXPECT_NEAR(w2(Vector3d(1.5, 1.5, 1.5)), 2.0, 1e-9);
  EXPECT_NEAR(w2(Vector3d(0.5, 0.5, 0.5)), 1.0, 1e-9);
  EXPECT_NEAR(w2(Vector3d(2.5, 2.5, 2.5)), 1.0, 1e-9);
  EXPECT_NEAR(w2(Vector3d(2.5, 0.5, 0.5)), 0.0, 1e-9);
  // One self-intersecting component: the second box shares the corner (2, 2, 0).
  TriangleMesh welded = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(2, 2, 2));
  testing::append_box(welded, Vector3d(0.5, 0.5, 0), Vector3d(2, 2, 3));
  const WindingNumber ws(welded);
  EXPECT_NEAR(ws(Vector3d(1, 1, 1)), 2.0, 1e-9);
  EXPECT_NEAR(ws(Vector3d(1, 1, 2.5)), 1.0, 1e-9);
  EXPECT_NEAR(ws(Vector3d(1, 1, 3.5)), 0.0, 1e-9);
  // A duplicated face adds its own solid angle, less than half a turn: w stays in (0.5, 1.5)
  // inside and (-0.5, 0.5) outside.
  TriangleMesh dup = testing::box_mesh(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
  dup.triangles.push_back(dup.triangles[0]);
  dup.triangles.push_back(dup.triangles[1]);
  const WindingNumber wd(dup);
  for (const Vector3d& p :
       testing::random_points(Vector3d::Constant(-0.5), Vector3d::Constant(1.5), 2000, 5)) {
    const double sdf = testing::box_sdf(Vector3d::Zero(), Vector3d::Ones(), p);
    if (std::abs(sdf) < 1e-3) continue;
    const double v = wd(p);
    if (sdf < 0) {
      EXPECT_GT(v, 0.5);
      EXPECT_LT(v, 1.5);
    } else {
      EXPECT_GT(v, -0.5);
      EXPECT_LT(v, 0.5);
    }
    EXPECT_EQ(wd.inside(p), sdf < 0) << p.transpose();
  }
}

// A curtain under the rim of a flat square sheet makes it a column, solid below.
TEST(WindingNumber, RimCurtainMakesASheetSolidBelow) {
  TriangleMesh sheet;
  sheet.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 3}};
  const WindingNumber bare(sheet);
  EXPECT_NEAR(bare(Vector3d(0.5, 0.5, -1e-6)), 0.5, 1e-5);  // an open sheet alone: +-0.5
  EXPECT_NEAR(bare(Vector3d(0.5, 0.5, 1e-6)), -0.5, 1e-5);
  const WindingNumber w(sheet, {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 0}}});
  EXPECT_EQ(w.num_curtain_edges(), 4u);
  EXPECT_NEAR(w(Vector3d(0.5, 0.5, -0.1)), 1.0, 1e-12);
  EXPECT_NEAR(w(Vector3d(0.3, 0.8, -50.0)), 1.0, 1e-8);
  EXPECT_NEAR(w(Vector3d(0.5, 0.5, 0.1)), 0.0, 1e-12);
  EXPECT_NEAR(w(Vector3d(1.5, 0.5, -0.1)), 0.0, 1e-12);
  EXPECT_THROW(WindingNumber(sheet, {{{0, 7}}}), std::invalid_argument);
  EXPECT_THROW(WindingNumber(sheet, {}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
