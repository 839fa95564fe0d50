#include "geometry/primitive_sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace motionopt {
namespace {

using Eigen::Vector3d;

double min_pairwise_distance(const std::vector<Vector3d>& p) {
  double best = 1e300;
  for (size_t a = 0; a < p.size(); ++a) {
    for (size_t b = a + 1; b < p.size(); ++b) best = std::min(best, (p[a] - p[b]).norm());
  }
  return best;
}

TEST(PrimitiveSampling, IcosphereLevelsLieOnTheSphere) {
  PointSamplingOptions o;
  for (int level = 0; level <= 3; ++level) {
    o.sphere_num_subdivisions = level;
    const std::vector<Vector3d> p = sample_sphere(0.3, o);
    // V = 10 * 4^level + 2 for a subdivided icosahedron.
    EXPECT_EQ(p.size(), static_cast<size_t>(10 * std::pow(4, level) + 2));
    for (const Vector3d& v : p) EXPECT_NEAR(v.norm(), 0.3, 1e-15);
    EXPECT_GT(min_pairwise_distance(p), 0.3 * 0.9 / std::pow(2, level));  // no duplicates
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& v : p) mean += v;
    EXPECT_LT(mean.norm() / p.size(), 1e-15);  // symmetric
  }
  // Each level keeps the previous vertices first, in the same order.
  o.sphere_num_subdivisions = 1;
  const std::vector<Vector3d> one = sample_sphere(1.0, o);
  o.sphere_num_subdivisions = 0;
  const std::vector<Vector3d> zero = sample_sphere(1.0, o);
  for (size_t k = 0; k < zero.size(); ++k) EXPECT_NEAR((one[k] - zero[k]).norm(), 0.0, 1e-15);
}

TEST(PrimitiveSampling, BoxGridSlicesBottomToTop) {
  PointSamplingOptions o;
  o.box_num_slices = 3;
  o.box_dim_x = 4;
  o.box_dim_y = 2;
  const Vector3d h(0.5, 0.2, 0.1);
  const std::vector<Vector3d> p = sample_box(h, o);
  ASSERT_EQ(p.size(), 24u);
  for (size_t k = 0; k < p.size(); ++k) {
    const int slice = static_cast<int>(k) / 8, i = (static_cast<int>(k) % 8) / 2, j = k % 2;
    EXPECT_NEAR(p[k].z(), -h.z() + slice * h.z(), 1e-15);
    EXPECT_NEAR(p[k].x(), -h.x() + i * 2 * h.x() / 3, 1e-15);
    EXPECT_NEAR(p[k].y(), -h.y() + j * 2 * h.y(), 1e-15);
  }
  o.box_num_slices = 1;
  EXPECT_NEAR(sample_box(h, o)[0].z(), -h.z(), 1e-15);  // torch.linspace with one point
  EXPECT_THROW(sample_box(Vector3d(0.1, 0.0, 0.1), o), std::invalid_argument);
}

TEST(PrimitiveSampling, CapsuleRingsAndOptionalHemispheres) {
  PointSamplingOptions o;
  o.capsule_num_circle_points = 5;
  o.capsule_num_cylinder_slices = 3;
  const double r = 0.05, hl = 0.2;
  std::vector<Vector3d> p = sample_capsule(r, hl, o);
  ASSERT_EQ(p.size(), 15u);
  for (size_t k = 0; k < p.size(); ++k) {
    const int c = static_cast<int>(k) / 3, s = k % 3;
    EXPECT_NEAR(std::hypot(p[k].x(), p[k].y()), r, 1e-15);
    EXPECT_NEAR(std::atan2(p[k].y(), p[k].x()), std::remainder(2 * M_PI * c / 5, 2 * M_PI), 1e-12);
    EXPECT_NEAR(p[k].z(), -hl + s * hl, 1e-15);
  }
  o.capsule_hemispheres = true;
  p = sample_capsule(r, hl, o);
  // The icosphere's vertices off the equator, upper ones first.
  std::vector<Vector3d> upper, lower;
  for (const Vector3d& v : sample_sphere(r, o)) {
    if (v.z() > 1e-5) upper.push_back(v);
    if (v.z() < -1e-5) lower.push_back(v);
  }
  ASSERT_EQ(p.size(), 15u + upper.size() + lower.size());
  ASSERT_GT(upper.size(), 0u);
  for (size_t k = 0; k < upper.size() + lower.size(); ++k) {
    const bool up = k < upper.size();
    const double cap = up ? hl : -hl;
    EXPECT_EQ(p[k], (up ? upper[k] : lower[k - upper.size()]) + Vector3d(0, 0, cap));
    EXPECT_NEAR((p[k] - Vector3d(0, 0, cap)).norm(), r, 1e-15);
    EXPECT_GT(std::abs(p[k].z()), hl);
  }
}

TEST(PrimitiveSampling, CylinderRingsAndCaps) {
  PointSamplingOptions o;
  const std::vector<Vector3d> p = sample_cylinder(0.1, 0.3, o);
  ASSERT_EQ(p.size(),
            static_cast<size_t>(o.cylinder_num_circle_points * o.cylinder_num_slices + 2));
  for (size_t k = 0; k + 2 < p.size(); ++k) {
    EXPECT_NEAR(std::hypot(p[k].x(), p[k].y()), 0.1, 1e-15);
    EXPECT_LE(std::abs(p[k].z()), 0.3 + 1e-15);
  }
  EXPECT_NEAR((p[p.size() - 2] - Vector3d(0, 0, -0.3)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.back() - Vector3d(0, 0, 0.3)).norm(), 0.0, 1e-15);
}

TEST(PrimitiveSampling, MeshSurfaceIsAreaWeightedAndDeterministic) {
  // Two squares in the plane z = 0, areas 1 and 3.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                {2, 0, 0}, {5, 0, 0}, {5, 1, 0}, {2, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  const std::vector<Vector3d> a = sample_mesh_surface(m, 4000, 7);
  const std::vector<Vector3d> b = sample_mesh_surface(m, 4000, 7);
  const std::vector<Vector3d> c = sample_mesh_surface(m, 4000, 8);
  ASSERT_EQ(a.size(), 4000u);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  EXPECT_FALSE(std::equal(a.begin(), a.end(), c.begin()));
  int small = 0;
  for (const Vector3d& p : a) {
    EXPECT_EQ(p.z(), 0.0);
    const bool in_small = p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1;
    const bool in_large = p.x() >= 2 && p.x() <= 5 && p.y() >= 0 && p.y() <= 1;
    EXPECT_TRUE(in_small || in_large) << p.transpose();
    small += in_small;
  }
  EXPECT_NEAR(small / 4000.0, 0.25, 0.03);  // binomial sd ~0.007
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(sample_mesh_surface(flat, 3, 1), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
