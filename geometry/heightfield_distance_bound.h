// Bounds on the SDF of PARC's blocky heightfield (geometry/heightfield_sdf.h: columns
// unbounded below, air beyond the grid), from the column under a point and range maxima of
// the heights (HeightMaxTable). Also answers the points where the exact SDF is plain, bit for
// bit as HeightfieldSignedDistance computes it.
#pragma once

#include "geometry/distance_bound.h"
#include "geometry/height_max_table.h"
#include "geometry/heightfield.h"

namespace motionopt {

class HeightfieldDistanceBound : public DistanceBound {
 public:
  explicit HeightfieldDistanceBound(const Heightfield& heightfield);

  double ball_lower_bound(const Eigen::Vector3d& centre, double radius) const override;
  void point_bounds(const Eigen::Vector3d* x, int n, double* lower, double* upper) const override;
  void lower_bounds_within_reach(const Eigen::Vector3d& centre, double radius, double reach,
                                 const Eigen::Vector3d* x, int n, double* lower) const override;

  // The exact SDF where it is plain: x over the interior of cell (i, j) at d = z - h from its
  // top, and every column within |d| (one cell of margin) no higher (d > 0) or no lower
  // (d < 0, window inside the grid: off the grid is air) than h. Then the closest surface
  // point is straight above/below: phi = d, gradient +z, `cell` = i * ny + j, the same bits
  // the exact search gives (sqrt(d * d) == |d|). False when the shortcut does not apply.
  bool plain_column(const Eigen::Vector3d& x, double* phi, Eigen::Vector3d* gradient,
                    int* cell) const;

 private:
  // Where x stands: near a cell border (a neighbour column could matter), off the grid, or
  // over the interior of cell (i, j).
  enum class Footing { kBorder, kOffGrid, kCell };
  Footing footing(const Eigen::Vector3d& x, int* i, int* j) const;
  // Highest column among the cells meeting [xlo, xhi] x [ylo, yhi], one cell of margin.
  double max_height_in(double xlo, double ylo, double xhi, double yhi) const;
  int cell_index(double v, double origin) const;

  double x0_, y0_, dx_, inv_dx_;
  int nx_, ny_;
  HeightMaxTable table_;
};

}  // namespace motionopt
