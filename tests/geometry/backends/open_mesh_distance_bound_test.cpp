// The bound of open meshes (geometry/embree/open_mesh_distance_bound.h) must hold for the
// values embree and mesh-exact give, everywhere: far off, under holes, beside curtains, behind
// fins; and still prove most points above a terrain sheet outside.
#include "geometry/embree/open_mesh_distance_bound.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "geometry/cgal/cgal_signed_distance.h"
#include "geometry/embree/embree_signed_distance.h"
#include "geometry/sdf_factory.h"
#include "geometry/terrain.h"
#include "tests/common/sloppy_meshes.h"

namespace motionopt {
namespace {

struct OpenCase {
  std::string name;
  TriangleMesh mesh;
};

// A rough sheet over [0, 4]^2 in 0.25 m cells (0.5 m relief) with holes on its slopes.
TriangleMesh rough_sheet_with_holes() {
  TriangleMesh m;
  const int n = 16;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = 0.25 * i, y = 0.25 * j;
      m.vertices.emplace_back(x, y, 0.5 * std::sin(1.5 * x) * std::cos(y));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if ((i >= 3 && i <= 5 && j >= 6 && j <= 8) || (i == 11 && j == 3)) continue;
      const int a = i * (n + 1) + j, b = (i + 1) * (n + 1) + j;
      m.triangles.emplace_back(a, b, b + 1);
      m.triangles.emplace_back(a, b + 1, a + 1);
    }
  m.source = "rough sheet with holes";
  return m;
}

// A unit box with every face an n x n grid, less the cells `drop(face, i, j)` names (faces
// z = 0, z = 1, y = 0, y = 1, x = 0, x = 1; cell (i, j) along the face's first and second
// axis). Open, and its rims face sideways or down: no curtain.
TriangleMesh gridded_box(int n, const std::function<bool(int, int, int)>& drop,
                         const std::string& name) {
  using Eigen::Vector3d;
  // Origin and two axes per face, ordered so that u x v points outward.
  const std::array<std::array<Vector3d, 3>, 6> faces = {{
      {Vector3d(0, 0, 0), Vector3d(0, 1, 0), Vector3d(1, 0, 0)},
      {Vector3d(0, 0, 1), Vector3d(1, 0, 0), Vector3d(0, 1, 0)},
      {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 0, 1)},
      {Vector3d(0, 1, 0), Vector3d(0, 0, 1), Vector3d(1, 0, 0)},
      {Vector3d(0, 0, 0), Vector3d(0, 0, 1), Vector3d(0, 1, 0)},
      {Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)},
  }};
  TriangleMesh m;
  for (int f = 0; f < 6; ++f) {
    const int first = static_cast<int>(m.vertices.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        m.vertices.push_back(faces[f][0] + faces[f][1] * i / n + faces[f][2] * j / n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (drop(f, i, j)) continue;
        const int a = first + i * (n + 1) + j, b = first + (i + 1) * (n + 1) + j;
        m.triangles.emplace_back(a, b, b + 1);
        m.triangles.emplace_back(a, b + 1, a + 1);
      }
  }
  m.source = name;
  return m;
}

// A flat 4 x 4 x 0.4 box with a fin rising outward from its top edge: its boundary faces up,
// so it is curtained (a column below the fin).
TriangleMesh box_with_curtained_fin() {
  TriangleMesh m = testing::box_mesh(Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 4, 0.4));
  testing::append_triangle(m, Eigen::Vector3d(0, 4, 0.4), Eigen::Vector3d(4, 4, 0.4),
                           Eigen::Vector3d(2, 5.2, 0.8));
  m.source = "box with a curtained fin";
  return m;
}

std::vector<OpenCase> open_cases() {
  std::vector<OpenCase> out;
  for (const testing::SloppyMesh& m : testing::damaged_meshes())
    if (m.open) out.push_back({m.name, m.mesh});
  for (const testing::SloppyMesh& m : testing::sloppy_meshes())
    if (m.name.find("fan") != std::string::npos || m.name.find("dangling") != std::string::npos)
      out.push_back({m.name, m.mesh});
  out.push_back({"rough sheet with holes", rough_sheet_with_holes()});
  out.push_back(
      {"box with a window",
       gridded_box(
           4, [](int f, int i, int j) { return f == 5 && i % 3 && j % 3; }, "box with a window")});
  // Its top gone and the upper half of one side: the hole's rim bends over an edge, and the
  // surface w = 0.5 spanning it cuts the corner, away from every face.
  out.push_back({"box with a bent hole",
                 gridded_box(
                     4, [](int f, int i, int) { return f == 1 || (f == 3 && i >= 2); },
                     "box with a bent hole")});
  out.push_back({"box with a curtained fin", box_with_curtained_fin()});
  return out;
}

std::unique_ptr<SignedDistance> backend_on(const TriangleMesh& mesh, const std::string& name) {
  SdfOptions o;
  o.backend = name;
  return make_signed_distance(terrain_from_mesh(mesh), o);
}

// Random points over the mesh's box grown by 1.5 m, plus points crowded around every rim edge
// (holes' spans, curtains, fins), where the sign changes away from faces.
std::vector<Eigen::Vector3d> probe_points(const SolidMesh& solid) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (const Eigen::Vector3d& v : solid.oriented.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::vector<Eigen::Vector3d> points =
      testing::random_points(lo.array() - 1.5, hi.array() + 1.5, 6000, 17);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> offset(0.0, 0.15);
  std::uniform_real_distribution<double> along(0.0, 1.0), depth(0.0, 2.0);
  for (const auto* rim : {&solid.open_rim, &solid.curtained_rim})
    for (const auto& e : *rim)
      for (int k = 0; k < 12; ++k) {
        const Eigen::Vector3d on = e[0] + along(rng) * (e[1] - e[0]);
        points.push_back(on + Eigen::Vector3d(offset(rng), offset(rng), offset(rng)));
        // Beside the curtain under the edge, on both sides of it.
        points.push_back(on + Eigen::Vector3d(0.02 * offset(rng), 0.02 * offset(rng), -depth(rng)));
      }
  return points;
}

TEST(OpenMeshDistanceBound, HoldsForEmbreeAndMeshExactOnEveryOpenFile) {
  for (const OpenCase& c : open_cases()) {
    for (const std::string name : {"embree", "mesh-exact"}) {
      const auto sdf = backend_on(c.mesh, name);
      const std::string what = c.name + " " + name;
      ASSERT_FALSE(sdf->exact()) << what;
      const SolidMesh& solid = name == "embree"
                                   ? dynamic_cast<const EmbreeSignedDistance&>(*sdf).solid()
                                   : dynamic_cast<const CgalSignedDistance&>(*sdf).solid();
      ASSERT_NE(sdf->distance_bound(), nullptr) << what;
      const DistanceBound& bound = *sdf->distance_bound();
      const std::vector<Eigen::Vector3d> points = probe_points(solid);
      std::vector<double> phi(points.size()), lower(points.size()), upper(points.size());
      sdf->query(points.data(), points.size(), phi.data(), nullptr);
      bound.point_bounds(points.data(), static_cast<int>(points.size()), lower.data(),
                         upper.data());
      int proven = 0;
      for (size_t k = 0; k < points.size(); ++k) {
        ASSERT_LE(lower[k], phi[k]) << what << " at " << points[k].transpose();
        ASSERT_GE(upper[k], phi[k]) << what << " at " << points[k].transpose();
        proven += lower[k] > 0.0;
      }
      EXPECT_GT(proven, static_cast<int>(points.size()) / 10) << what;  // it does prove things
      // Balls: the bound of a ball holds at points inside it.
      std::mt19937_64 rng(11);
      std::uniform_real_distribution<double> unit(-1.0, 1.0), radius(0.0, 0.4);
      for (size_t k = 0; k < points.size(); k += 7) {
        const double r = radius(rng);
        const double ball = bound.ball_lower_bound(points[k], r);
        for (int s = 0; s < 4; ++s) {
          Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
          if (d.norm() > 1.0) d.normalize();
          const Eigen::Vector3d y = points[k] + r * d;
          double v = 0.0;
          sdf->query(&y, 1, &v, nullptr);
          ASSERT_LE(ball, v) << what << " ball " << points[k].transpose() << " r " << r;
        }
      }
      std::printf(
          "  %-36s %-10s %zu of %zu nodes proven outside; %d of %zu probes\n", c.name.c_str(),
          name.c_str(), dynamic_cast<const OpenMeshDistanceBound&>(bound).proven_outside_nodes(),
          dynamic_cast<const OpenMeshDistanceBound&>(bound).num_nodes(), proven, points.size());
    }
  }
}

// On open meshes embree signs by the winding number behind faces too (a hole's span is no
// face): the same sign as mesh-exact everywhere off the surface, which the bound relies on.
// (Signed by the face behind it, embree called 690 of 20,000 random points around the box
// with a bent hole "inside" beyond that span.)
TEST(OpenMeshDistanceBound, EmbreeAndMeshExactSignOpenMeshesAlike) {
  for (const OpenCase& c : open_cases()) {
    const auto embree = backend_on(c.mesh, "embree");
    const auto exact = backend_on(c.mesh, "mesh-exact");
    const std::vector<Eigen::Vector3d> points =
        probe_points(dynamic_cast<const EmbreeSignedDistance&>(*embree).solid());
    std::vector<double> a(points.size()), b(points.size());
    embree->query(points.data(), points.size(), a.data(), nullptr);
    exact->query(points.data(), points.size(), b.data(), nullptr);
    int differ = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      EXPECT_NEAR(std::abs(a[k]), std::abs(b[k]), 1e-9)
          << c.name << " at " << points[k].transpose();
      if (std::abs(b[k]) > 1e-6) differ += (a[k] < 0) != (b[k] < 0);
    }
    EXPECT_EQ(differ, 0) << c.name;
  }
}

// Where a character walks: 0.3 to 1.5 m above the sheet, away from its holes and its rim,
// nearly every point is proven outside (so culling skips its query).
TEST(OpenMeshDistanceBound, ProvesPointsAboveATerrainSheetOutside) {
  const testing::SloppyMesh sheet = testing::damaged_meshes()[0];
  ASSERT_TRUE(sheet.open);
  for (const std::string name : {"embree", "mesh-exact"}) {
    const auto sdf = backend_on(sheet.mesh, name);
    ASSERT_NE(sdf->distance_bound(), nullptr) << name;
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& p : testing::random_points(Eigen::Vector3d(0.3, 0.3, 0.3),
                                                           Eigen::Vector3d(3.7, 3.7, 1.5), 2000, 3))
      if (!sheet.near_defect(p)) points.push_back(p);
    std::vector<double> lower(points.size()), upper(points.size());
    sdf->distance_bound()->point_bounds(points.data(), static_cast<int>(points.size()),
                                        lower.data(), upper.data());
    int proven = 0;
    for (double l : lower) proven += l > 0.0;
    EXPECT_GT(proven, 0.9 * points.size()) << name;
    std::printf("  %s: %d of %zu points above the sheet proven outside\n", name.c_str(), proven,
                points.size());
  }
}

}  // namespace
}  // namespace motionopt
