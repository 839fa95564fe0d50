#include "geometry/procedural_terrain.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>


namespace motionopt {
namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every platform, unlike std distributions.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }
int uniform_int(std::mt19937_64& rng, int lo, int hi) {  // inclusive
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}

Heightfield empty_heightfield(const HeightfieldGrid& grid, double height, const char* what) {
  if (grid.nx <= 0 || grid.ny <= 0 || !(grid.dx > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": grid needs nx, ny > 0 and dx > 0, got " +
                                std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
                                ", dx=" + std::to_string(grid.dx));
  }
  Heightfield hf;
  hf.nx = grid.nx;
  hf.ny = grid.ny;
  hf.dx = grid.dx;
  hf.min_point = grid.min_point;
  hf.heights.assign(static_cast<size_t>(grid.nx) * grid.ny, height);
  return hf;
}

// Random rectangles of 1..max_cells cells a side; calls f(i, j) for every covered cell.
template <typename F>
void for_random_rectangles(const HeightfieldGrid& grid, int count, int max_cells,
                           std::mt19937_64& rng, F&& per_rectangle) {
  max_cells = std::max(1, max_cells);
  for (int r = 0; r < count; ++r) {
    const int w = uniform_int(rng, 1, std::min(max_cells, grid.nx));
    const int h = uniform_int(rng, 1, std::min(max_cells, grid.ny));
    const int i0 = uniform_int(rng, 0, grid.nx - w);
    const int j0 = uniform_int(rng, 0, grid.ny - h);
    per_rectangle(i0, j0, w, h);
  }
}

}  // namespace

Heightfield flat_heightfield(const HeightfieldGrid& grid, double height) {
  return empty_heightfield(grid, height, "flat_heightfield");
}

Heightfield stairs_heightfield(const HeightfieldGrid& grid, double step_height, int step_cells) {
  if (step_cells <= 0) throw std::invalid_argument("stairs_heightfield: step_cells must be > 0");
  Heightfield hf = empty_heightfield(grid, 0.0, "stairs_heightfield");
  for (int i = 0; i < hf.nx; ++i) {
    for (int j = 0; j < hf.ny; ++j) hf.height(i, j) = (i / step_cells) * step_height;
  }
  return hf;
}

Heightfield boxes_heightfield(const HeightfieldGrid& grid, int count, double min_height,
                              double max_height, int max_cells, std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "boxes_heightfield");
  std::mt19937_64 rng(seed);
  for_random_rectangles(grid, count, max_cells, rng, [&](int i0, int j0, int w, int h) {
    const double top = uniform(rng, min_height, max_height);
    for (int i = i0; i < i0 + w; ++i) {
      for (int j = j0; j < j0 + h; ++j) hf.height(i, j) = std::max(hf.height(i, j), top);
    }
  });
  return hf;
}

Heightfield pits_heightfield(const HeightfieldGrid& grid, int count, double depth, int max_cells,
                             std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "pits_heightfield");
  std::mt19937_64 rng(seed);
  for_random_rectangles(grid, count, max_cells, rng, [&](int i0, int j0, int w, int h) {
    for (int i = i0; i < i0 + w; ++i) {
      for (int j = j0; j < j0 + h; ++j) hf.height(i, j) = -depth;
    }
  });
  return hf;
}

Heightfield random_heightfield(const HeightfieldGrid& grid, double min_height, double max_height,
                               std::uint64_t seed) {
  Heightfield hf = empty_heightfield(grid, 0.0, "random_heightfield");
  std::mt19937_64 rng(seed);
  for (double& h : hf.heights) h = uniform(rng, min_height, max_height);
  return hf;
}

}  // namespace motionopt
