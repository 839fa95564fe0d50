// Highest (and lowest) column of a heightfield over any rectangle of cells in O(1) blocks: square
// sparse table, level k holding the max over 2^k x 2^k cells. Built once per terrain; the
// heightfield's distance bound (heightfield_distance_bound.h) reads it.
#pragma once

#include <vector>

#include "geometry/heightfield.h"

namespace motionopt {

class HeightMaxTable {
 public:
  explicit HeightMaxTable(const Heightfield& hf);
  // Max height over cells [i0, i1] x [j0, j1] (clipped to the grid); -inf when empty.
  double max_over(int i0, int j0, int i1, int j1) const;
  // Lowest column over the same (clipped) rectangle; +inf when empty.
  double min_over(int i0, int j0, int i1, int j1) const;
  // Column (i, j), inside the grid.
  double height(int i, int j) const { return levels_[0][static_cast<std::size_t>(i) * ny_ + j]; }

 private:
  template <bool kMax>
  double reduce(int i0, int j0, int i1, int j1) const;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<double>> levels_;  // levels_[k][i * ny + j], max
  std::vector<std::vector<double>> min_levels_;
};

}  // namespace motionopt
