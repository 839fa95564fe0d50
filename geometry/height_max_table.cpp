#include "geometry/height_max_table.h"

#include <algorithm>
#include <limits>

namespace motionopt {

namespace {
template <class Op>
std::vector<std::vector<double>> build_levels(const std::vector<double>& base, int nx, int ny,
                                              Op op) {
  std::vector<std::vector<double>> levels{base};
  for (int size = 2; size <= std::max(nx, ny); size *= 2) {
    const std::vector<double>& prev = levels.back();
    const int half = size / 2;
    std::vector<double> next(prev.size());
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        double h = prev[i * ny + j];
        if (i + half < nx) h = op(h, prev[(i + half) * ny + j]);
        if (j + half < ny) h = op(h, prev[i * ny + j + half]);
        if (i + half < nx && j + half < ny) h = op(h, prev[(i + half) * ny + j + half]);
        next[i * ny + j] = h;
      }
    }
    levels.push_back(std::move(next));
  }
  return levels;
}
}  // namespace

HeightMaxTable::HeightMaxTable(const Heightfield& hf) : nx_(hf.nx), ny_(hf.ny) {
  levels_ = build_levels(hf.heights, nx_, ny_, [](double a, double b) { return std::max(a, b); });
  min_levels_ =
      build_levels(hf.heights, nx_, ny_, [](double a, double b) { return std::min(a, b); });
}

double HeightMaxTable::max_over(int i0, int j0, int i1, int j1) const {
  return reduce<true>(i0, j0, i1, j1);
}
double HeightMaxTable::min_over(int i0, int j0, int i1, int j1) const {
  return reduce<false>(i0, j0, i1, j1);
}

template <bool kMax>
double HeightMaxTable::reduce(int i0, int j0, int i1, int j1) const {
  i0 = std::max(i0, 0);
  j0 = std::max(j0, 0);
  i1 = std::min(i1, nx_ - 1);
  j1 = std::min(j1, ny_ - 1);
  constexpr double kEmpty =
      kMax ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  if (i0 > i1 || j0 > j1) return kEmpty;
  const int extent = std::min(i1 - i0 + 1, j1 - j0 + 1);
  // The largest level whose blocks fit the shorter side: floor(log2(extent)), if built.
  const int k = std::min(31 - __builtin_clz(static_cast<unsigned>(extent)),
                         static_cast<int>(levels_.size()) - 1);
  const int s = 1 << k;
  const double* level = (kMax ? levels_[k] : min_levels_[k]).data();
  const int last_i = i1 - s + 1, last_j = j1 - s + 1;  // blocks flush with the far edges
  double h = kEmpty;
  for (int i = i0;; i += s) {
    const double* row = level + static_cast<std::size_t>(std::min(i, last_i)) * ny_;
    for (int j = j0;; j += s) {
      const double v = row[std::min(j, last_j)];
      h = kMax ? std::max(h, v) : std::min(h, v);
      if (j >= last_j) break;
    }
    if (i >= last_i) break;
  }
  return h;
}

}  // namespace motionopt
