#include "optim/height_max_table.h"

#include <algorithm>
#include <limits>

namespace motionopt {

HeightMaxTable::HeightMaxTable(const Heightfield& hf) : nx_(hf.nx), ny_(hf.ny) {
  levels_.push_back(hf.heights);
  for (int size = 2; size <= std::max(nx_, ny_); size *= 2) {
    const std::vector<double>& prev = levels_.back();
    const int half = size / 2;
    std::vector<double> next(prev.size());
    for (int i = 0; i < nx_; ++i) {
      for (int j = 0; j < ny_; ++j) {
        double h = prev[i * ny_ + j];
        if (i + half < nx_) h = std::max(h, prev[(i + half) * ny_ + j]);
        if (j + half < ny_) h = std::max(h, prev[i * ny_ + j + half]);
        if (i + half < nx_ && j + half < ny_) h = std::max(h, prev[(i + half) * ny_ + j + half]);
        next[i * ny_ + j] = h;
      }
    }
    levels_.push_back(std::move(next));
  }
}

double HeightMaxTable::max_over(int i0, int j0, int i1, int j1) const {
  i0 = std::max(i0, 0);
  j0 = std::max(j0, 0);
  i1 = std::min(i1, nx_ - 1);
  j1 = std::min(j1, ny_ - 1);
  if (i0 > i1 || j0 > j1) return -std::numeric_limits<double>::infinity();
  const int extent = std::min(i1 - i0 + 1, j1 - j0 + 1);
  int k = 0;
  while ((2 << k) <= extent && k + 1 < static_cast<int>(levels_.size())) ++k;
  const int s = 1 << k;
  const std::vector<double>& level = levels_[k];
  double h = -std::numeric_limits<double>::infinity();
  // Blocks of side s starting every s cells, the last one flush with the far edge.
  for (int i = i0;; i += s) {
    const int bi = std::min(i, i1 - s + 1);
    for (int j = j0;; j += s) {
      const int bj = std::min(j, j1 - s + 1);
      h = std::max(h, level[bi * ny_ + bj]);
      if (bj + s > j1) break;
    }
    if (bi + s > i1) break;
  }
  return h;
}

}  // namespace motionopt
