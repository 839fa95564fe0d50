#include "geometry/heightfield_distance_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motionopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline int floor_to_int(double v) {
  const int i = static_cast<int>(v);
  return v < i ? i - 1 : i;
}

}  // namespace

HeightfieldDistanceBound::HeightfieldDistanceBound(const Heightfield& hf)
    : x0_(hf.min_point.x() - 0.5 * hf.dx),
      y0_(hf.min_point.y() - 0.5 * hf.dx),
      dx_(hf.dx),
      inv_dx_(1.0 / hf.dx),
      nx_(hf.nx),
      ny_(hf.ny),
      table_(hf) {}

HeightfieldDistanceBound::Footing HeightfieldDistanceBound::footing(const Eigen::Vector3d& x,
                                                                    int* i, int* j) const {
  constexpr double kBorder = 1e-6;  // in cells; wide enough for any rounding of the cell index
  const double gx = (x.x() - x0_) * inv_dx_, gy = (x.y() - y0_) * inv_dx_;
  // Non-finite or huge coordinates: let the backend answer (a NaN must reach the loss).
  if (!(std::abs(gx) < 1e9 && std::abs(gy) < 1e9 && std::isfinite(x.z()))) return Footing::kBorder;
  const int fi = floor_to_int(gx), fj = floor_to_int(gy);
  const double rx = gx - fi, ry = gy - fj;
  if (rx < kBorder || rx > 1.0 - kBorder || ry < kBorder || ry > 1.0 - kBorder)
    return Footing::kBorder;
  if (fi < 0 || fj < 0 || fi >= nx_ || fj >= ny_) return Footing::kOffGrid;
  *i = fi;
  *j = fj;
  return Footing::kCell;
}

int HeightfieldDistanceBound::cell_index(double v, double origin) const {
  // Clamped so that far-away coordinates cannot overflow an int; the table clips anyway.
  return floor_to_int(std::clamp((v - origin) * inv_dx_, -4.0, 4.0 + std::max(nx_, ny_)));
}

double HeightfieldDistanceBound::max_height_in(double xlo, double ylo, double xhi,
                                               double yhi) const {
  return table_.max_over(cell_index(xlo, x0_) - 1, cell_index(ylo, y0_) - 1,
                         cell_index(xhi, x0_) + 1, cell_index(yhi, y0_) + 1);
}

// Every point of the ball is over a cell of the window (one cell of margin), so a column
// outside it is more than dx away horizontally; a column inside it is no higher than h_max,
// so phi >= z - h_max outside it and phi >= -(h - z) >= z - h_max inside it.
double HeightfieldDistanceBound::ball_lower_bound(const Eigen::Vector3d& c, double r) const {
  if (!(c.allFinite() && std::isfinite(r))) return -kInf;
  const double h_max = max_height_in(c.x() - r, c.y() - r, c.x() + r, c.y() + r);
  return std::min(c.z() - r - h_max, dx_);
}

// Over the interior of cell (i, j) the point is in the solid exactly when z <= h: outside, its
// own column is z - h away and any other one at least the horizontal distance to the cell's
// border; inside, the air straight above is h - z away.
void HeightfieldDistanceBound::point_bounds(const Eigen::Vector3d* x, int n, double* lower,
                                            double* upper) const {
  for (int k = 0; k < n; ++k) {
    int i = 0, j = 0;
    switch (footing(x[k], &i, &j)) {
      case Footing::kBorder:
        lower[k] = -kInf;
        upper[k] = kInf;
        break;
      case Footing::kOffGrid: {
        // Air down to -inf: the solid is the grid's columns, at least the horizontal
        // distance to the grid's rectangle away (> 0 off the border).
        const double ex = std::max({0.0, x0_ - x[k].x(), x[k].x() - (x0_ + nx_ * dx_)});
        const double ey = std::max({0.0, y0_ - x[k].y(), x[k].y() - (y0_ + ny_ * dx_)});
        lower[k] = (1.0 - 1e-9) * std::max(ex, ey);
        upper[k] = kInf;
        break;
      }
      case Footing::kCell: {
        const double above = x[k].z() - table_.height(i, j);
        if (above > 0.0) {
          const double gx = x[k].x() - (x0_ + i * dx_), gy = x[k].y() - (y0_ + j * dx_);
          // Less a little: the backend rounds its corner differences differently.
          const double border = (1.0 - 1e-9) * std::min({gx, dx_ - gx, gy, dx_ - gy});
          lower[k] = std::min(above, border);
          upper[k] = above;
        } else {
          lower[k] = above;
          upper[k] = 0.0;
        }
        break;
      }
    }
  }
}

// A surface point within reach of x[k] lies over a cell of the window around the ball grown
// by reach, at height <= h_max; so phi(x[k]) >= z - h_max whenever phi(x[k]) <= reach.
void HeightfieldDistanceBound::lower_bounds_within_reach(const Eigen::Vector3d& c, double r,
                                                         double reach, const Eigen::Vector3d* x,
                                                         int n, double* lower) const {
  const double grown = r + reach;
  const double h_max =
      std::isfinite(grown) && c.allFinite()
          ? max_height_in(c.x() - grown, c.y() - grown, c.x() + grown, c.y() + grown)
          : kInf;
  for (int k = 0; k < n; ++k) lower[k] = std::isfinite(x[k].z()) ? x[k].z() - h_max : -kInf;
}

bool HeightfieldDistanceBound::plain_column(const Eigen::Vector3d& x, double* phi,
                                            Eigen::Vector3d* gradient, int* cell) const {
  int i = 0, j = 0;
  if (footing(x, &i, &j) != Footing::kCell) return false;
  const double h = table_.height(i, j);
  const double d = x.z() - h;
  if (d == 0.0) return false;
  const double r = std::abs(d);
  if (!(r * inv_dx_ < 1e8)) return false;  // the window's indices must fit an int
  // A neighbour column's distance sqrt(e^2 + d^2) (e: to the cell's border) must round above
  // |d|, or the search could pick the neighbour at a tie: e^2 >= 1e-14 d^2 >> 2^-53 d^2.
  const double gx = x.x() - (x0_ + i * dx_), gy = x.y() - (y0_ + j * dx_);
  if (!(std::min({gx, dx_ - gx, gy, dx_ - gy}) > 1e-7 * r)) return false;
  const int i0 = floor_to_int((x.x() - r - x0_) * inv_dx_) - 1;
  const int j0 = floor_to_int((x.y() - r - y0_) * inv_dx_) - 1;
  const int i1 = floor_to_int((x.x() + r - x0_) * inv_dx_) + 1;
  const int j1 = floor_to_int((x.y() + r - y0_) * inv_dx_) + 1;
  if (d > 0.0) {
    if (table_.max_over(i0, j0, i1, j1) > h) return false;
    *phi = d;
  } else {
    if (i0 < 0 || j0 < 0 || i1 >= nx_ || j1 >= ny_) return false;
    if (table_.min_over(i0, j0, i1, j1) < h) return false;
    *phi = -(h - x.z());
  }
  if (gradient) *gradient = Eigen::Vector3d::UnitZ();
  if (cell) *cell = i * ny_ + j;
  return true;
}

}  // namespace motionopt
