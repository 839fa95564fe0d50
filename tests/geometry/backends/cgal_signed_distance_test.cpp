#include "geometry/cgal/cgal_signed_distance.h"

#include <gtest/gtest.h>

#include "tests/common/finite_difference.h"
#include "tests/geometry/backends/backend_test_meshes.h"
#include "tests/geometry/backends/sdf_contract.h"

namespace motionopt {
namespace {

using testing::random_points;

const Eigen::Vector3d kLo(-0.5, 0.2, 0.0), kHi(1.5, 1.0, 0.7);

TEST(CgalSignedDistance, EqualsTheExactBoxDistanceInsideAndOutside) {
  const CgalSignedDistance sdf(testing::box_mesh(kLo, kHi));
  const auto points = random_points(kLo.array() - 1.0, kHi.array() + 1.0, 1000, 12);
  std::vector<double> values(points.size());
  std::vector<Eigen::Vector3d> gradients(points.size());
  sdf.query(points.data(), points.size(), values.data(), gradients.data());
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d g;
    const double exact = testing::box_sdf(kLo, kHi, points[i], &g);
    EXPECT_NEAR(values[i], exact, 1e-12) << points[i].transpose();
    EXPECT_NEAR((gradients[i] - g).norm(), 0.0, 1e-9) << points[i].transpose();
  }
}

TEST(CgalSignedDistance, GradientMatchesCentralDifferences) {
  const CgalSignedDistance sdf(testing::l_prism_mesh());
  const double h = 1e-6;
  int checked = 0;
  for (const Eigen::Vector3d& p :
       random_points(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(3, 2, 3), 300, 6)) {
    double v;
    Eigen::Vector3d g;
    sdf.query(&p, 1, &v, &g);
    const Eigen::Vector3d fd = testing::central_difference_3d(
        [&](const Eigen::Vector3d& x) { return sdf.value(x); }, p, h);
    if (std::abs(fd.norm() - 1.0) > 1e-4 || std::abs(v) < 1e-3) continue;
    ++checked;
    EXPECT_NEAR((g - fd).norm(), 0.0, 1e-5) << p.transpose();
  }
  EXPECT_GT(checked, 240);
}

// An open box (no lid) is no longer refused: the winding number signs it, the solid cut
// near the missing lid's plane; report() names the open component.
TEST(CgalSignedDistance, SignsAnOpenMeshByWindingNumber) {
  TriangleMesh open = testing::box_mesh(kLo, kHi);
  open.source = "open box";
  open.triangles.pop_back();
  open.triangles.pop_back();  // no lid
  const CgalSignedDistance sdf(open);
  EXPECT_EQ(sdf.solid().report.open_components, 1u) << sdf.report();
  const Eigen::Vector3d inside = 0.5 * (kLo + kHi) - Eigen::Vector3d(0, 0, 0.25 * (kHi - kLo).z());
  EXPECT_LT(sdf.value(inside), 0.0);
  EXPECT_GT(sdf.value(kLo - Eigen::Vector3d::Constant(0.1)), 0.0);
}

TEST(CgalSignedDistance, WeldsDuplicatedVertices) {
  // Each triangle with vertices of its own: a closed surface only after welding.
  const TriangleMesh welded = testing::box_mesh(kLo, kHi);
  TriangleMesh soup;
  soup.source = "box soup";
  for (const Eigen::Vector3i& t : welded.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(welded.vertices[t[k]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  const CgalSignedDistance sdf(soup);
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(0.5, 0.6, 0.3)),
              testing::box_sdf(kLo, kHi, {0.5, 0.6, 0.3}), 1e-12);
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(0.5, 0.6, 1.3)), 0.6, 1e-12);
}

TEST(CgalSignedDistance, NonFinitePointsGetNaN) {
  testing::expect_nan_at_non_finite_points(CgalSignedDistance(testing::box_mesh(kLo, kHi)),
                                           Eigen::Vector3d(0.5, 0.4, 0.3));
}

TEST(CgalSignedDistance, NameAndMemory) {
  const CgalSignedDistance sdf(testing::box_mesh(kLo, kHi));
  EXPECT_EQ(sdf.name(), "mesh-exact");
  EXPECT_GT(sdf.memory_bytes(), 0u);
}

}  // namespace
}  // namespace motionopt
