#include "geometry/heightfield_distance_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/heightfield_sdf.h"

namespace motionopt {
namespace {

// Steps and plateaus (runs of equal columns, where plain_column applies).
Heightfield steps_and_plateaus(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Heightfield hf;
  hf.nx = 14;
  hf.ny = 11;
  hf.dx = 0.2;
  hf.min_point = Eigen::Vector2d(-1.0, 0.5);
  for (int i = 0; i < hf.nx; ++i)
    for (int j = 0; j < hf.ny; ++j) hf.heights.push_back(0.0);
  for (int i = 0; i < hf.nx; ++i)
    for (int j = 0; j < hf.ny; ++j)
      hf.height(i, j) = (i / 3 + j / 4) % 3 == 0 ? 0.4 : std::round(4 * u(rng)) * 0.1;
  return hf;
}

std::vector<Eigen::Vector3d> points_around(const Heightfield& hf, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(hf.min_point.x() - 0.6,
                                           hf.min_point.x() + hf.nx * hf.dx + 0.4);
  std::uniform_real_distribution<double> y(hf.min_point.y() - 0.6,
                                           hf.min_point.y() + hf.ny * hf.dx + 0.4);
  std::uniform_real_distribution<double> z(-0.8, 1.5);
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < n; ++k) p.emplace_back(x(rng), y(rng), z(rng));
  // Exactly on a cell border and on a column top.
  p.emplace_back(hf.min_point.x() + 0.5 * hf.dx, hf.min_point.y() + 0.3 * hf.dx, 0.2);
  p.emplace_back(hf.min_point.x() + 0.1 * hf.dx, hf.min_point.y() + 0.2 * hf.dx, hf.height(0, 0));
  return p;
}

TEST(HeightfieldDistanceBound, PointBoundsHoldAndDecideTheSignOverCells) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Heightfield hf = steps_and_plateaus(seed);
    const HeightfieldDistanceBound bound(hf);
    const std::vector<Eigen::Vector3d> p = points_around(hf, 3000, seed);
    std::vector<double> lower(p.size()), upper(p.size());
    bound.point_bounds(p.data(), static_cast<int>(p.size()), lower.data(), upper.data());
    int decided = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double phi = heightfield_sdf_brute_force(hf, p[k]).value;
      EXPECT_LE(lower[k], phi) << p[k].transpose();
      EXPECT_GE(upper[k], phi) << p[k].transpose();
      decided += lower[k] > 0.0 || upper[k] <= 0.0;
    }
    EXPECT_GT(decided, static_cast<int>(0.95 * p.size())) << "the bounds must be useful";
  }
}

TEST(HeightfieldDistanceBound, BallAndReachBoundsHold) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (unsigned seed = 0; seed < 3; ++seed) {
    const Heightfield hf = steps_and_plateaus(seed);
    const HeightfieldDistanceBound bound(hf);
    const std::vector<Eigen::Vector3d> centres = points_around(hf, 300, seed + 10);
    int positive = 0;
    for (const Eigen::Vector3d& c : centres) {
      const double r = 0.05 + 0.3 * std::abs(u(rng));
      std::vector<Eigen::Vector3d> ball;
      for (int k = 0; k < 40; ++k) {
        Eigen::Vector3d d(u(rng), u(rng), u(rng));
        if (d.norm() > 1.0) d.normalize();
        ball.push_back(c + r * d);
      }
      const double ball_lower = bound.ball_lower_bound(c, r);
      positive += ball_lower > 0.0;
      double min_phi = std::numeric_limits<double>::infinity();
      std::vector<double> phi;
      for (const Eigen::Vector3d& q : ball) {
        phi.push_back(heightfield_sdf_brute_force(hf, q).value);
        min_phi = std::min(min_phi, phi.back());
      }
      EXPECT_LE(ball_lower, min_phi) << c.transpose() << " r " << r;
      for (double reach : {0.0, 0.05, 0.3, 2.0}) {
        std::vector<double> lower(ball.size());
        bound.lower_bounds_within_reach(c, r, reach, ball.data(), static_cast<int>(ball.size()),
                                        lower.data());
        for (std::size_t k = 0; k < ball.size(); ++k)
          if (phi[k] <= reach) {
            EXPECT_LE(lower[k], phi[k]) << ball[k].transpose();
          }
      }
    }
    EXPECT_GT(positive, 30);
  }
}

TEST(HeightfieldDistanceBound, PlainColumnsGiveTheSearchsBits) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Heightfield hf = steps_and_plateaus(seed);
    const HeightfieldDistanceBound bound(hf);
    int plain = 0;
    for (const Eigen::Vector3d& p : points_around(hf, 3000, seed + 20)) {
      double phi = 0.0;
      Eigen::Vector3d g;
      int cell = -1;
      if (!bound.plain_column(p, &phi, &g, &cell)) continue;
      ++plain;
      const HeightfieldSdfSample s = heightfield_sdf_brute_force(hf, p);
      EXPECT_EQ(phi, s.value) << p.transpose();
      EXPECT_EQ(g, s.gradient) << p.transpose();
      EXPECT_EQ(cell, s.cell) << p.transpose();
    }
    EXPECT_GT(plain, 200);
  }
}

TEST(HeightfieldDistanceBound, NonFinitePointsAreLeftToTheBackend) {
  const Heightfield hf = steps_and_plateaus(1);
  const HeightfieldDistanceBound bound(hf);
  const Eigen::Vector3d p[2] = {Eigen::Vector3d(std::nan(""), 0, 0),
                                Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity())};
  double lower[2], upper[2];
  bound.point_bounds(p, 2, lower, upper);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(lower[k], -std::numeric_limits<double>::infinity());
    EXPECT_EQ(upper[k], std::numeric_limits<double>::infinity());
  }
  EXPECT_FALSE(bound.ball_lower_bound(p[0], 0.1) > 0.0);
  double phi;
  EXPECT_FALSE(bound.plain_column(p[0], &phi, nullptr, nullptr));
}

}  // namespace
}  // namespace motionopt
