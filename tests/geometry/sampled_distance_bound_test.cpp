#include "geometry/sampled_distance_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motionopt {
namespace {

// Exact SDF of two boxes' union (outside: the distance to the union; inside: the deeper of the
// two boxes' depths, exact where one box holds the point). Counts its queries.
class TwoBoxes : public SignedDistance {
 public:
  void query(const Eigen::Vector3d* p, std::size_t n, double* v,
             Eigen::Vector3d* g) const override {
    for (std::size_t k = 0; k < n; ++k) {
      v[k] = std::min(box(p[k], Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d(2, 1.5, 0.5)),
                      box(p[k], Eigen::Vector3d(1.0, 0.5, 0.6), Eigen::Vector3d(0.3, 0.4, 0.6)));
      if (g) g[k].setZero();
    }
  }
  std::string name() const override { return "two-boxes"; }
  std::size_t memory_bytes() const override { return 0; }
  static double box(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
    const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
};

TEST(SampledDistanceBound, BoundsHoldEverywhereAndDecideMostPoints) {
  const TwoBoxes sdf;
  const Eigen::Vector3d lo(-2, -1.5, -1), hi(2, 1.5, 1.2);
  SampledDistanceBoundOptions o;
  o.spacing = 0.1;
  const SampledDistanceBound bound(sdf, lo, hi, o);
  EXPECT_EQ(bound.spacing(), 0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-4, 4), y(-3, 3), z(-2, 3);
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 20000; ++k) p.emplace_back(x(rng), y(rng), z(rng));
  std::vector<double> lower(p.size()), upper(p.size()), reach(p.size());
  bound.point_bounds(p.data(), static_cast<int>(p.size()), lower.data(), upper.data());
  bound.lower_bounds_within_reach(Eigen::Vector3d::Zero(), 10.0, 0.1, p.data(),
                                  static_cast<int>(p.size()), reach.data());
  int decided = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    double phi;
    sdf.query(&p[k], 1, &phi, nullptr);
    EXPECT_LE(lower[k], phi) << p[k].transpose();
    EXPECT_GE(upper[k], phi) << p[k].transpose();
    EXPECT_LE(reach[k], phi) << p[k].transpose();
    const bool in_grid =
        (p[k].array() >= lo.array() - 0.1).all() && (p[k].array() <= hi.array() + 0.1).all();
    if (in_grid) {
      EXPECT_LE(upper[k] - lower[k], 0.1 * std::sqrt(3.0) + 1e-6) << p[k].transpose();
    }
    decided += lower[k] > 0.0 || upper[k] <= 0.0;
  }
  EXPECT_GT(decided, static_cast<int>(0.9 * p.size()));
  // Balls, outside and straddling the surface.
  std::uniform_real_distribution<double> r(0.0, 0.5), u(-1, 1);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d c(x(rng), y(rng), z(rng));
    const double radius = r(rng);
    const double ball = bound.ball_lower_bound(c, radius);
    for (int s = 0; s < 30; ++s) {
      Eigen::Vector3d d(u(rng), u(rng), u(rng));
      if (d.norm() > 1) d.normalize();
      double phi;
      const Eigen::Vector3d q = c + radius * d;
      sdf.query(&q, 1, &phi, nullptr);
      EXPECT_LE(ball, phi) << c.transpose() << " r " << radius;
    }
  }
}

TEST(SampledDistanceBound, KeepsToItsNodeBudgetAndRefusesBadInput) {
  const TwoBoxes sdf;
  SampledDistanceBoundOptions o;
  o.spacing = 0.01;
  o.max_nodes = 20000;
  const SampledDistanceBound bound(sdf, Eigen::Vector3d(-2, -1.5, -1), Eigen::Vector3d(2, 1.5, 1.2),
                                   o);
  EXPECT_LE(bound.num_nodes(), o.max_nodes);
  EXPECT_GT(bound.spacing(), 0.01);
  EXPECT_THROW(SampledDistanceBound(sdf, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1)),
               std::invalid_argument);
  o = SampledDistanceBoundOptions();
  o.spacing = -1;
  EXPECT_THROW(SampledDistanceBound(sdf, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), o),
               std::invalid_argument);
  const Eigen::Vector3d nan(std::nan(""), 0, 0);
  double lower, upper;
  bound.point_bounds(&nan, 1, &lower, &upper);
  EXPECT_EQ(lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(upper, std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace motionopt
