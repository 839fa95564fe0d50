#include "geometry/heightfield_sdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "geometry/procedural_terrain.h"

namespace motionopt {
namespace {

using Eigen::Vector3d;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

// Random points in a box that reaches well beyond the grid, below and above it.
std::vector<Vector3d> random_points(const Heightfield& hf, int count, double margin, double zlo,
                                    double zhi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double xlo = hf.min_point.x() - 0.5 * hf.dx - margin;
  const double xhi = hf.min_point.x() + (hf.nx - 0.5) * hf.dx + margin;
  const double ylo = hf.min_point.y() - 0.5 * hf.dx - margin;
  const double yhi = hf.min_point.y() + (hf.ny - 0.5) * hf.dx + margin;
  std::vector<Vector3d> points;
  for (int k = 0; k < count; ++k) {
    points.emplace_back(uniform(rng, xlo, xhi), uniform(rng, ylo, yhi), uniform(rng, zlo, zhi));
  }
  return points;
}

void expect_matches_brute_force(const HeightfieldSignedDistance& sdf,
                                const std::vector<Vector3d>& points,
                                const HeightfieldCellRect* region = nullptr) {
  int inside = 0, outside = 0;
  for (const Vector3d& p : points) {
    const HeightfieldSdfSample fast = region ? sdf.sample_in_region(p, *region) : sdf.sample(p);
    const HeightfieldSdfSample ref = heightfield_sdf_brute_force(sdf.heightfield(), p, region);
    ASSERT_NEAR(fast.value, ref.value, 1e-9) << "p = " << p.transpose();
    // Gradients agree unless two boxes tie (then either one is a valid subgradient).
    if (fast.cell == ref.cell) {
      EXPECT_NEAR((fast.gradient - ref.gradient).norm(), 0.0, 1e-9) << "p = " << p.transpose();
      EXPECT_NEAR((fast.closest - ref.closest).norm(), 0.0, 1e-9) << "p = " << p.transpose();
    }
    EXPECT_NEAR(fast.gradient.norm(), 1.0, 1e-12);
    // The closest point is at distance |phi|.
    EXPECT_NEAR((fast.closest - p).norm(), std::abs(fast.value), 1e-9);
    (fast.value < 0 ? inside : outside)++;
  }
  // The sample sets are built to exercise both branches.
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
}

TEST(HeightfieldSdf, MatchesBruteForceOnRandomCells) {
  HeightfieldGrid grid{23, 17, 0.1, Eigen::Vector2d(-1.0, 0.5)};
  const Heightfield hf = random_heightfield(grid, -0.5, 1.0, 7);
  const HeightfieldSignedDistance sdf(hf);
  expect_matches_brute_force(sdf, random_points(hf, 4000, 0.6, -1.5, 2.0, 1));
}

TEST(HeightfieldSdf, MatchesBruteForceOnBoxesPitsAndStairs) {
  HeightfieldGrid grid{40, 33, 0.1, Eigen::Vector2d(0.3, -2.0)};
  for (const Heightfield& hf :
       {boxes_heightfield(grid, 25, 0.1, 1.2, 8, 3), pits_heightfield(grid, 12, 0.8, 9, 4),
        stairs_heightfield(grid, 0.15, 3)}) {
    const HeightfieldSignedDistance sdf(hf);
    expect_matches_brute_force(sdf, random_points(hf, 2500, 0.5, -1.2, 1.8, 2));
    // Close to the surface, the way body points sit.
    std::vector<Vector3d> near;
    std::mt19937_64 rng(5);
    for (const Vector3d& p : random_points(hf, 2000, 0.0, 0.0, 0.0, 6)) {
      const HeightfieldSdfSample s = heightfield_sdf_brute_force(hf, p);
      near.push_back(s.closest + Vector3d(uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05),
                                          uniform(rng, -0.05, 0.05)));
    }
    expect_matches_brute_force(sdf, near);
  }
}

TEST(HeightfieldSdf, FarAboveDeepBelowAndFarOutside) {
  HeightfieldGrid grid{64, 50, 0.05, Eigen::Vector2d(0.0, 0.0)};
  const Heightfield hf = boxes_heightfield(grid, 40, 0.2, 2.0, 10, 11);
  const HeightfieldSignedDistance sdf(hf);
  std::vector<Vector3d> points = random_points(hf, 300, 0.0, 50.0, 100.0, 8);  // far above
  for (const Vector3d& p : random_points(hf, 300, 0.0, -40.0, -5.0, 9)) points.push_back(p);
  for (const Vector3d& p : random_points(hf, 300, 30.0, -3.0, 3.0, 10)) points.push_back(p);
  expect_matches_brute_force(sdf, points);
  // Deep below the grid the nearest air is beyond the grid's border (no terrain there).
  const HeightfieldSdfSample s = sdf.sample(Vector3d(0.4, 0.3, -1000.0));
  const double border = 0.3 + 0.025;  // y distance to the lower border of the grid
  EXPECT_NEAR(s.value, -border, 1e-12);
  EXPECT_EQ(s.cell, -1);
  EXPECT_NEAR((s.gradient - Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
}

TEST(HeightfieldSdf, LargeGridAndThinGrids) {
  for (const HeightfieldGrid& grid : {HeightfieldGrid{300, 257, 0.02, Eigen::Vector2d(1, 1)},
                                      HeightfieldGrid{1, 40, 0.1, Eigen::Vector2d(0, 0)},
                                      HeightfieldGrid{37, 1, 0.1, Eigen::Vector2d(0, 0)},
                                      HeightfieldGrid{1, 1, 0.3, Eigen::Vector2d(0, 0)}}) {
    const Heightfield hf = random_heightfield(grid, 0.0, 1.0, 12);
    const HeightfieldSignedDistance sdf(hf);
    expect_matches_brute_force(sdf, random_points(hf, 400, 1.0, -3.0, 4.0, 13));
  }
}

TEST(HeightfieldSdf, FlatGroundIsHeightDifferenceInTheInterior) {
  const Heightfield hf =
      flat_heightfield(HeightfieldGrid{50, 50, 0.1, Eigen::Vector2d::Zero()}, 0.25);
  const HeightfieldSignedDistance sdf(hf);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) {
    // Far enough from the border that the border is never closer.
    const Vector3d p(uniform(rng, 1.5, 3.4), uniform(rng, 1.5, 3.4), uniform(rng, -0.8, 1.0));
    const HeightfieldSdfSample s = sdf.sample(p);
    EXPECT_NEAR(s.value, p.z() - 0.25, 1e-12);
    EXPECT_NEAR((s.gradient - Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  }
}

TEST(HeightfieldSdf, FaceNormalsOnTheSurface) {
  Heightfield hf = flat_heightfield(HeightfieldGrid{4, 4, 1.0, Eigen::Vector2d::Zero()}, 0.0);
  hf.height(2, 1) = 1.0;  // column over x in [1.5, 2.5], y in [0.5, 1.5]
  const HeightfieldSignedDistance sdf(hf);
  struct Case {
    Vector3d p, normal;
  };
  for (const Case& c : {Case{{2.0, 1.0, 1.0}, Vector3d::UnitZ()},     // top of the column
                        Case{{1.5, 1.0, 0.5}, -Vector3d::UnitX()},    // its -x wall
                        Case{{2.5, 1.1, 0.5}, Vector3d::UnitX()},     // its +x wall
                        Case{{2.1, 1.5, 0.3}, Vector3d::UnitY()},     // its +y wall
                        Case{{0.7, 2.2, 0.0}, Vector3d::UnitZ()}}) {  // the ground
    const HeightfieldSdfSample s = sdf.sample(c.p);
    EXPECT_EQ(s.value, 0.0) << c.p.transpose();
    EXPECT_NEAR((s.gradient - c.normal).norm(), 0.0, 1e-12) << c.p.transpose();
  }
}

TEST(HeightfieldSdf, GradientMatchesCentralDifferences) {
  HeightfieldGrid grid{30, 30, 0.1, Eigen::Vector2d(0.0, 0.0)};
  const Heightfield hf = boxes_heightfield(grid, 20, 0.1, 1.0, 7, 21);
  const HeightfieldSignedDistance sdf(hf);
  const double h = 1e-6;
  int checked = 0;
  for (const Vector3d& p : random_points(hf, 3000, 0.5, -1.0, 1.5, 22)) {
    const HeightfieldSdfSample s = sdf.sample(p);
    if (std::abs(s.value) < 1e-4) continue;  // on the surface the gradient jumps
    Vector3d fd;
    bool same_box = true;
    for (int a = 0; a < 3; ++a) {
      Vector3d e = Vector3d::Zero();
      e[a] = h;
      const HeightfieldSdfSample plus = sdf.sample(p + e), minus = sdf.sample(p - e);
      same_box = same_box && plus.cell == s.cell && minus.cell == s.cell;
      fd[a] = (plus.value - minus.value) / (2 * h);
    }
    if (!same_box) continue;  // near a tie (medial axis, concave step): kink
    EXPECT_NEAR((fd - s.gradient).norm(), 0.0, 1e-6) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 2500);
}

TEST(HeightfieldSdf, RegionTreatsCellsOutsideAsAir) {
  HeightfieldGrid grid{40, 40, 0.1, Eigen::Vector2d(0.0, 0.0)};
  const Heightfield hf = boxes_heightfield(grid, 30, 0.1, 1.0, 8, 31);
  const HeightfieldSignedDistance sdf(hf);
  const HeightfieldCellRect region = sdf.cells_overlapping({1.0, 0.8}, {2.6, 3.1});
  EXPECT_EQ(region.i_begin, 10);
  EXPECT_EQ(region.j_begin, 8);
  EXPECT_EQ(region.i_end, 27);
  EXPECT_EQ(region.j_end, 32);
  expect_matches_brute_force(sdf, random_points(hf, 2000, 0.3, -1.0, 1.5, 32), &region);
  // Batch form equals the single-point form.
  const std::vector<Vector3d> points = random_points(hf, 100, 0.3, -1.0, 1.5, 33);
  std::vector<double> values(points.size());
  std::vector<Vector3d> gradients(points.size());
  sdf.query_in_region(region, points.data(), points.size(), values.data(), gradients.data());
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(values[k], sdf.sample_in_region(points[k], region).value);
  }
  EXPECT_THROW(sdf.query_in_region(HeightfieldCellRect{0, 0, 41, 5}, points.data(), 1,
                                   values.data(), nullptr),
               std::invalid_argument);
}

TEST(HeightfieldSdf, HintsNeverChangeResults) {
  HeightfieldGrid grid{50, 45, 0.1, Eigen::Vector2d(0.0, 0.0)};
  const Heightfield hf = boxes_heightfield(grid, 30, 0.1, 1.5, 8, 41);
  const HeightfieldSignedDistance sdf(hf);
  const std::vector<Vector3d> points = random_points(hf, 3000, 0.5, -1.0, 2.0, 42);
  std::vector<double> values(points.size()), hinted(points.size());
  std::vector<Vector3d> gradients(points.size()), hinted_gradients(points.size());
  std::mt19937_64 rng(43);
  std::vector<int> hints(points.size());
  for (int& h : hints) h = static_cast<int>(rng() % (hf.nx * hf.ny + 10)) - 5;  // some invalid
  sdf.query(points.data(), points.size(), values.data(), gradients.data());
  sdf.query_with_hints(points.data(), points.size(), hinted.data(), hinted_gradients.data(),
                       hints.data());
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(values[k], hinted[k]);
    EXPECT_EQ(hints[k], sdf.sample(points[k]).cell);
  }
}

TEST(HeightfieldSdf, CappedIsTheMinimumOfPhiAndTheCap) {
  HeightfieldGrid grid{60, 50, 0.1, Eigen::Vector2d(0.0, 0.0)};
  const Heightfield hf = boxes_heightfield(grid, 40, 0.1, 1.5, 8, 61);
  const HeightfieldSignedDistance sdf(hf);
  const double cap = 0.3;
  const std::vector<Vector3d> points = random_points(hf, 4000, 0.5, -1.0, 3.0, 62);
  int capped = 0, exact = 0;
  for (const Vector3d& p : points) {
    const HeightfieldSdfSample ref = heightfield_sdf_brute_force(hf, p);
    const HeightfieldSdfSample s = sdf.sample_capped(p, cap);
    if (ref.value < cap - 1e-12) {
      ASSERT_NEAR(s.value, ref.value, 1e-9) << p.transpose();
      if (s.cell == ref.cell) {
        EXPECT_NEAR((s.gradient - ref.gradient).norm(), 0.0, 1e-9);
      }
      ++exact;
    } else if (ref.value > cap + 1e-12) {
      EXPECT_EQ(s.value, cap);
      EXPECT_EQ(s.gradient, Vector3d::Zero());
      EXPECT_EQ(s.cell, -1);
      ++capped;
    }
  }
  EXPECT_GT(capped, 500);
  EXPECT_GT(exact, 500);
  std::vector<double> values(points.size());
  std::vector<Vector3d> gradients(points.size());
  sdf.query_capped(points.data(), points.size(), cap, values.data(), gradients.data());
  for (size_t k = 0; k < points.size(); k += 13) {
    EXPECT_EQ(values[k], sdf.sample_capped(points[k], cap).value);
  }
  EXPECT_THROW(sdf.query_capped(points.data(), 1, 0.0, values.data(), nullptr),
               std::invalid_argument);
}

TEST(HeightfieldSdf, ParallelBatchEqualsSerialAndHandlesNaN) {
  HeightfieldGrid grid{64, 64, 0.05, Eigen::Vector2d(0.0, 0.0)};
  const HeightfieldSignedDistance sdf(random_heightfield(grid, 0.0, 0.5, 51));
  std::vector<Vector3d> points = random_points(sdf.heightfield(), 20000, 0.2, -0.5, 1.0, 52);
  points[17] = Vector3d(std::nan(""), 0.0, 0.0);
  std::vector<double> values(points.size());
  sdf.query(points.data(), points.size(), values.data(), nullptr);
  EXPECT_TRUE(std::isnan(values[17]));
  for (size_t k = 0; k < points.size(); k += 97) {
    if (k != 17) {
      EXPECT_EQ(values[k], sdf.value(points[k]));
    }
  }
  EXPECT_GT(sdf.memory_bytes(), 64u * 64u * sizeof(double));
  EXPECT_EQ(sdf.name(), "heightfield");
}

TEST(HeightfieldSdf, RejectsInvalidHeightfields) {
  Heightfield hf = flat_heightfield(HeightfieldGrid{3, 3, 0.1, Eigen::Vector2d::Zero()});
  hf.heights.pop_back();
  EXPECT_THROW(HeightfieldSignedDistance{hf}, std::invalid_argument);
  hf = flat_heightfield(HeightfieldGrid{3, 3, 0.1, Eigen::Vector2d::Zero()});
  hf.height(1, 1) = std::nan("");
  EXPECT_THROW(HeightfieldSignedDistance{hf}, std::invalid_argument);
}

}  // namespace
}  // namespace motionopt
