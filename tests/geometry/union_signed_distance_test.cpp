// The union of members is their minimum: split a scene into one primitives SDF per solid and
// the union gives the same bits as the primitives backend over the whole scene.
#include "geometry/union_signed_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "geometry/primitives_signed_distance.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

TEST(UnionSignedDistance, IsTheMinimumOfItsMembers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5), r(0.1, 0.5);
  const SolidType types[] = {SolidType::kBox, SolidType::kSphere, SolidType::kCapsule,
                             SolidType::kCylinder, SolidType::kEllipsoid};
  std::vector<Solid> solids;
  std::vector<std::shared_ptr<const SignedDistance>> members;
  for (int i = 0; i < 12; ++i) {
    Solid s;
    s.type = types[i % 5];
    s.size = Eigen::Vector4d(r(rng), r(rng), r(rng), 0);
    s.pos = Vector3d(u(rng), u(rng), u(rng));
    s.rot = Eigen::Quaterniond(Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), 1).normalized()));
    s.name = "solid " + std::to_string(i);
    solids.push_back(s);
    members.push_back(std::make_shared<PrimitivesSignedDistance>(std::vector<Solid>{s}, s.name));
  }
  const PrimitivesSignedDistance whole(solids, "whole");
  const UnionSignedDistance united(members, "united");
  EXPECT_EQ(united.name(), "united");
  // More points than one chunk (256), and a non-finite one.
  std::vector<Vector3d> points;
  for (int i = 0; i < 1000; ++i) points.push_back(Vector3d(u(rng), u(rng), u(rng)));
  points[700] = Vector3d(std::nan(""), 0, 0);
  std::vector<double> a(points.size()), b(points.size());
  std::vector<Vector3d> ga(points.size()), gb(points.size());
  whole.query(points.data(), points.size(), a.data(), ga.data());
  united.query(points.data(), points.size(), b.data(), gb.data());
  int inside = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    if (k == 700) {
      EXPECT_TRUE(std::isnan(b[k]));
      continue;
    }
    ASSERT_EQ(a[k], b[k]) << k;
    ASSERT_EQ(ga[k], gb[k]) << k;
    inside += b[k] < 0;
  }
  EXPECT_GT(inside, 20);
  std::vector<double> values_only(points.size());
  united.query(points.data(), points.size(), values_only.data(), nullptr);
  for (size_t k = 0; k < points.size(); ++k) {
    if (k != 700) {
      ASSERT_EQ(values_only[k], b[k]);
    }
  }
  // With each member's box: the same bits, fewer questions.
  std::vector<std::pair<Vector3d, Vector3d>> boxes;
  for (const Solid& s : solids) {
    const double reach = s.size.head<3>().norm() + s.size[1];  // holds every type here
    boxes.emplace_back(s.pos.array() - reach, s.pos.array() + reach);
  }
  const UnionSignedDistance boxed(members, boxes, "boxed");
  std::vector<double> c(points.size());
  std::vector<Vector3d> gc(points.size());
  boxed.query(points.data(), points.size(), c.data(), gc.data());
  for (size_t k = 0; k < points.size(); ++k) {
    if (k == 700) {
      EXPECT_TRUE(std::isnan(c[k]));
      continue;
    }
    ASSERT_EQ(c[k], b[k]) << k;
    ASSERT_EQ(gc[k], gb[k]) << k;
  }
  EXPECT_THROW(UnionSignedDistance(members, {}, "no boxes"), std::invalid_argument);
  EXPECT_THROW(UnionSignedDistance({}, "none"), std::invalid_argument);
  EXPECT_THROW(UnionSignedDistance({nullptr}, "null"), std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
