// Exact signed distance to PARC's blocky heightfield (NOTES-sdf-backends.md §5).
//
// Solid: the union of the box columns R_ij x (-inf, h_ij]. Columns are unbounded below and
// the air above them is unbounded above (PARC clips at z = -10 and +10; we do not, so a point
// high above the terrain reads as far outside, not as penetrating). Outside the grid (or the
// region, see below) there is no terrain: those cells are air all the way down.
// phi = distance to the solid outside it, -(distance to the air) inside it.
// Gradient: (p - q) / |p - q| with q the closest point (sign flipped inside); on a face the
// face normal; at ties (concave steps, medial axis) the gradient of one of the tied boxes.
//
// Search: the 3 x 3 cells around the query first, then a depth-first descent of a max-height
// (outside) or min-height (inside) pyramid restricted to the disc that can still hold a closer
// box. Near the surface this costs a handful of box evaluations per point. Points straight
// over a column top with nothing higher near (or under one with nothing lower) are answered
// first, without the search, with the same bits (HeightfieldDistanceBound::plain_column).
// Its distance bound (SignedDistance::distance_bound) is a HeightfieldDistanceBound.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/heightfield.h"
#include "geometry/heightfield_distance_bound.h"
#include "geometry/signed_distance.h"

namespace motionopt {

// Half-open cell rectangle [i_begin, i_end) x [j_begin, j_end) of a heightfield.
struct HeightfieldCellRect {
  int i_begin = 0, j_begin = 0, i_end = 0, j_end = 0;
  bool empty() const { return i_begin >= i_end || j_begin >= j_end; }
};

// What the search found for one point.
struct HeightfieldSdfSample {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // closest point of the surface
  // Flat index i * ny + j of the box that gave the distance (solid column outside, air
  // column inside); -1 when it is the air outside the grid/region.
  int cell = -1;
};

class HeightfieldSignedDistance : public SignedDistance {
 public:
  explicit HeightfieldSignedDistance(const Heightfield& heightfield);

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override;
  std::string name() const override { return "heightfield"; }
  std::size_t memory_bytes() const override;
  bool exact() const override { return true; }

  // One point, everything the search knows. `hint_cell` (a flat cell index, e.g. the `cell`
  // of this point in the previous optimizer iteration; -1 for none) only speeds the search
  // up: any box's distance is an upper bound, so the value does not depend on it. At exact
  // ties (the medial axis) the hinted box wins, so gradient and cell may follow the hint.
  HeightfieldSdfSample sample(const Eigen::Vector3d& p, int hint_cell = -1) const;
  // Batch with warm starts: hint_cells[k] is read as a hint and overwritten with the new
  // argmin cell. gradients may be null.
  void query_with_hints(const Eigen::Vector3d* points, std::size_t count, double* values,
                        Eigen::Vector3d* gradients, int* hint_cells) const override;

  // min(phi, max_distance), max_distance > 0: exact below max_distance; at or above it the
  // value is max_distance with a zero gradient, cell -1 and closest = p. The search never
  // looks farther than max_distance, so points high above the terrain cost little. For terms
  // that only see terrain nearby (penetration, contact within a band).
  HeightfieldSdfSample sample_capped(const Eigen::Vector3d& p, double max_distance,
                                     int hint_cell = -1) const;
  void query_capped(const Eigen::Vector3d* points, std::size_t count, double max_distance,
                    double* values, Eigen::Vector3d* gradients) const;

  // PARC's localized variant (motion_terrain_contact_loss_localized): only the cells of
  // `region` are terrain; everything outside it is air. Same exact search, clipped.
  HeightfieldSdfSample sample_in_region(const Eigen::Vector3d& p, const HeightfieldCellRect& region,
                                        int hint_cell = -1) const;
  void query_in_region(const HeightfieldCellRect& region, const Eigen::Vector3d* points,
                       std::size_t count, double* values, Eigen::Vector3d* gradients) const;
  // Cells whose rectangles meet the axis-aligned box [lo, hi] (x, y), clipped to the grid.
  HeightfieldCellRect cells_overlapping(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

  const Heightfield& heightfield() const { return hf_; }
  HeightfieldCellRect full_grid() const { return {0, 0, hf_.nx, hf_.ny}; }

 private:
  struct Level {
    int nx = 0, ny = 0;
    double block_width = 0.0;          // 2^l dx, kept: the search asks for it per level
    std::vector<double> max_h, min_h;  // per 2^l x 2^l block, index I * ny + J
  };
  HeightfieldSdfSample sample_impl(const Eigen::Vector3d& p, const HeightfieldCellRect& region,
                                   int hint_cell, double max_distance) const;
  template <bool kInside>
  HeightfieldSdfSample search(const Eigen::Vector3d& p, const HeightfieldCellRect& region,
                              int own_i, int own_j, int hint_cell, double max_distance) const;

  Heightfield hf_;
  std::shared_ptr<const HeightfieldDistanceBound> bound_;
  double x0_ = 0.0, y0_ = 0.0;  // lower corner of cell (0, 0)
  std::vector<Level> levels_;   // levels_[0] = cells
};

// Reference: the same definition evaluated over every cell of `region` (whole grid when
// null). O(cells) per point; for tests.
HeightfieldSdfSample heightfield_sdf_brute_force(const Heightfield& heightfield,
                                                 const Eigen::Vector3d& p,
                                                 const HeightfieldCellRect* region = nullptr);

}  // namespace motionopt
