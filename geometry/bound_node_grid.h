// The coarse grid of nodes a sampled distance bound keeps values on: nodes one spacing
// beyond a box on every side, the spacing grown until the count fits, and the nearest node
// of any point (clamped to the grid, so every point has one).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace motionopt {

struct BoundNodeGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double spacing = 0.0, inv_spacing = 0.0;
  int n[3] = {0, 0, 0};

  BoundNodeGrid() = default;
  // Covers [lo, hi] (finite, lo <= hi) with nodes `spacing` apart (grown by 1.25 until at
  // most max_nodes >= 8 fit).
  BoundNodeGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing_wanted,
                std::size_t max_nodes)
      : spacing(spacing_wanted) {
    const Eigen::Vector3d extent = hi - lo;
    auto count = [&](double e) { return static_cast<std::size_t>(std::ceil(e / spacing)) + 3; };
    while (count(extent.x()) * count(extent.y()) * count(extent.z()) > max_nodes) spacing *= 1.25;
    inv_spacing = 1.0 / spacing;
    origin = lo - Eigen::Vector3d::Constant(spacing);
    for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(count(extent[a]));
  }

  std::size_t size() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * n[1] + j) * n[2] + k;
  }
  Eigen::Vector3d node(int i, int j, int k) const {
    return origin + spacing * Eigen::Vector3d(i, j, k);
  }

  // The node nearest to x (clamped to the grid) and the distance to it; false for a
  // non-finite x.
  bool nearest(const Eigen::Vector3d& x, std::size_t* node_index, double* distance) const {
    if (!x.allFinite()) return false;
    int ijk[3];
    Eigen::Vector3d at;
    for (int a = 0; a < 3; ++a) {
      // Clamped first, so truncating g + 0.5 rounds (inline, where std::round is a libm
      // call); any node gives a valid bound, the nearest the tightest.
      const double g =
          std::clamp((x[a] - origin[a]) * inv_spacing, 0.0, static_cast<double>(n[a] - 1));
      ijk[a] = std::min(static_cast<int>(g + 0.5), n[a] - 1);
      at[a] = origin[a] + spacing * ijk[a];
    }
    *node_index = index(ijk[0], ijk[1], ijk[2]);
    *distance = (x - at).norm();
    return true;
  }
};

}  // namespace motionopt
