// PARC's SubTerrain: hf[i][j] is the height of the cell centred at
// min_point + (i * dx, j * dx), cell size dx by dx; the solid is the union of box columns
// below each height (SPEC-losses.md, "Heightfield terrain"). Columns are unbounded below.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace motionopt {

struct Heightfield {
  int nx = 0, ny = 0;
  double dx = 1.0;
  Eigen::Vector2d min_point = Eigen::Vector2d::Zero();  // centre of cell (0, 0), world
  std::vector<double> heights;  // nx * ny, index i * ny + j (row-major as hf[i][j])
  // PARC's hf_maxmin [nx, ny, 2]; kept so files round-trip; empty when absent.
  std::vector<double> maxmin;

  double height(int i, int j) const { return heights[static_cast<size_t>(i) * ny + j]; }
  double& height(int i, int j) { return heights[static_cast<size_t>(i) * ny + j]; }
  // Throws std::invalid_argument when sizes disagree, dx <= 0 or a height is not finite.
  void validate(const char* what) const;
};

}  // namespace motionopt
