// Closing open terrain sheets: the result is a solid every mesh backend accepts, and the
// sheets it cannot close are named errors.
#include "geometry/terrain_sheet_closure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/mesh_check.h"

namespace motionopt {
namespace {

double bump(double x, double y) { return 0.3 * std::sin(1.3 * x) * std::cos(0.9 * y); }

// An n x n vertex grid over [0, 4] x [0, 3], faces up; its rim has collinear vertices.
TriangleMesh bumpy_sheet(int n, bool with_hole = false) {
  TriangleMesh m;
  m.source = "sheet";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = 4.0 * i / (n - 1), y = 3.0 * j / (n - 1);
      m.vertices.emplace_back(x, y, bump(x, y));
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      if (with_hole && i == n / 2 && j == n / 2) continue;
      const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  return m;
}

TEST(TerrainSheetClosure, GivesAWatertightSolidUnderTheSheet) {
  const TriangleMesh sheet = bumpy_sheet(21);
  ASSERT_GT(check_mesh(sheet).boundary_edges, 0u);
  const TriangleMesh solid = close_terrain_sheet(sheet, 1.0);
  const MeshReport r = check_mesh(solid);
  EXPECT_TRUE(r.watertight()) << r.summary();
  EXPECT_EQ(r.degenerate_triangles, 0u) << r.summary();
  // Volume: the area (12 m^2) times the mean height above the floor, 1 m below the lowest
  // vertex.
  double lowest = 1e9, mean_height = 0.0;
  for (const auto& v : sheet.vertices) lowest = std::min(lowest, v.z());
  // The sheet's own volume above z = 0 (its triangles interpolate the bump linearly).
  double above_zero = 0.0;
  for (const auto& t : sheet.triangles) {
    const auto& a = sheet.vertices[t[0]];
    const auto& b = sheet.vertices[t[1]];
    const auto& c = sheet.vertices[t[2]];
    const double area = 0.5 * std::abs((b - a).head<2>().x() * (c - a).head<2>().y() -
                                       (b - a).head<2>().y() * (c - a).head<2>().x());
    above_zero += area * (a.z() + b.z() + c.z()) / 3.0;
  }
  mean_height = above_zero / 12.0;
  EXPECT_NEAR(r.signed_volume, 12.0 * (mean_height - (lowest - 1.0)), 1e-9);
  // The sheet's own vertices and triangles come first, unchanged.
  for (size_t k = 0; k < sheet.vertices.size(); ++k) EXPECT_EQ(solid.vertices[k], sheet.vertices[k]);
  for (size_t k = 0; k < sheet.triangles.size(); ++k) EXPECT_EQ(solid.triangles[k], sheet.triangles[k]);
}

void expect_error(const TriangleMesh& m, const std::string& what) {
  try {
    close_terrain_sheet(m, 1.0);
    FAIL() << "no error, expected " << what;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("sheet: cannot close", 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(TerrainSheetClosure, NamesWhatItCannotClose) {
  expect_error(bumpy_sheet(9, true), "more than one boundary loop");
  TriangleMesh down = bumpy_sheet(9);
  for (auto& t : down.triangles) std::swap(t[1], t[2]);
  expect_error(down, "runs clockwise seen from above");
  const TriangleMesh solid = close_terrain_sheet(bumpy_sheet(5), 1.0);
  TriangleMesh closed = solid;
  closed.source = "sheet";
  expect_error(closed, "no boundary");
  // Two sheets side by side share no rim: two loops.
  TriangleMesh two = bumpy_sheet(5);
  const TriangleMesh other = bumpy_sheet(5);
  const int base = static_cast<int>(two.vertices.size());
  for (auto v : other.vertices) two.vertices.push_back(v + Eigen::Vector3d(10, 0, 0));
  for (auto t : other.triangles) two.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  expect_error(two, "more than one boundary loop");
}

}  // namespace
}  // namespace motionopt
