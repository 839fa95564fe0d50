#include "geometry/height_max_table.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace motionopt {
namespace {

TEST(HeightMaxTable, MatchesBruteForceOnEveryRectangleShape) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  Heightfield hf;
  hf.nx = 13;
  hf.ny = 9;
  for (int i = 0; i < hf.nx * hf.ny; ++i) hf.heights.push_back(u(rng));
  const HeightMaxTable table(hf);
  for (int i0 = -2; i0 < hf.nx + 1; ++i0)
    for (int i1 = i0 - 1; i1 < hf.nx + 2; ++i1)
      for (int j0 = -1; j0 < hf.ny; j0 += 2)
        for (int j1 = j0 - 1; j1 < hf.ny + 2; ++j1) {
          double hi = -std::numeric_limits<double>::infinity();
          double lo = std::numeric_limits<double>::infinity();
          for (int i = std::max(0, i0); i <= std::min(i1, hf.nx - 1); ++i)
            for (int j = std::max(0, j0); j <= std::min(j1, hf.ny - 1); ++j) {
              hi = std::max(hi, hf.height(i, j));
              lo = std::min(lo, hf.height(i, j));
            }
          ASSERT_EQ(table.max_over(i0, j0, i1, j1), hi)
              << i0 << " " << j0 << " " << i1 << " " << j1;
          ASSERT_EQ(table.min_over(i0, j0, i1, j1), lo)
              << i0 << " " << j0 << " " << i1 << " " << j1;
        }
}

}  // namespace
}  // namespace motionopt
