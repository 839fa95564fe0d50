#include "geometry/heightfield_sdf.h"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "kinematics/serial_scope.h"

namespace motionopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxStack = 256;
constexpr std::size_t kParallelGrain = 2048;

// Axis-aligned column: [xlo, xhi] x [ylo, yhi] x (-inf, h] (solid) or [h, inf) (air).
struct Column {
  double xlo, xhi, ylo, yhi, h;
};

inline double gap(double v, double lo, double hi) {
  return std::max(0.0, std::max(lo - v, v - hi));
}

// Squared distance from p to a solid column (kInside = false) or an air column (true).
template <bool kInside>
inline double column_distance2(const Column& c, double x, double y, double z) {
  const double ex = gap(x, c.xlo, c.xhi);
  const double ey = gap(y, c.ylo, c.yhi);
  const double ez = kInside ? std::max(0.0, c.h - z) : std::max(0.0, z - c.h);
  return ex * ex + ey * ey + ez * ez;
}

// Fills value, closest and gradient for the argmin column at squared distance d2.
template <bool kInside>
void finish_column(const Column& c, const Eigen::Vector3d& p, double d2, HeightfieldSdfSample& s) {
  const Eigen::Vector3d q(std::clamp(p.x(), c.xlo, c.xhi), std::clamp(p.y(), c.ylo, c.yhi),
                          kInside ? std::max(p.z(), c.h) : std::min(p.z(), c.h));
  const double d = std::sqrt(d2);
  s.value = kInside ? -d : d;
  s.closest = q;
  if (d > 0.0) {
    s.gradient = kInside ? Eigen::Vector3d((q - p) / d) : Eigen::Vector3d((p - q) / d);
    return;
  }
  // On the column's boundary: the normal of the face p lies on (the largest excess is 0).
  const double cx = 0.5 * (c.xlo + c.xhi), cy = 0.5 * (c.ylo + c.yhi);
  const double excess_x = std::max(c.xlo - p.x(), p.x() - c.xhi);
  const double excess_y = std::max(c.ylo - p.y(), p.y() - c.yhi);
  const double excess_z = kInside ? c.h - p.z() : p.z() - c.h;
  // The solid's outward normal; inside, the air column's inward normal (same direction).
  const double flip = kInside ? -1.0 : 1.0;
  if (excess_z >= excess_x && excess_z >= excess_y) {
    s.gradient = Eigen::Vector3d::UnitZ();
  } else if (excess_x >= excess_y) {
    s.gradient = Eigen::Vector3d(flip * (p.x() >= cx ? 1.0 : -1.0), 0.0, 0.0);
  } else {
    s.gradient = Eigen::Vector3d(0.0, flip * (p.y() >= cy ? 1.0 : -1.0), 0.0);
  }
}

// Distance from p (inside the region's rectangle) to the air beyond the region's border.
struct VoidCandidate {
  double d;
  int side;  // 0: -x, 1: +x, 2: -y, 3: +y
};
inline VoidCandidate void_distance(double x, double y, double xlo, double xhi, double ylo,
                                   double yhi) {
  VoidCandidate v{x - xlo, 0};
  if (xhi - x < v.d) v = {xhi - x, 1};
  if (y - ylo < v.d) v = {y - ylo, 2};
  if (yhi - y < v.d) v = {yhi - y, 3};
  v.d = std::max(0.0, v.d);
  return v;
}

void finish_void(const VoidCandidate& v, const Eigen::Vector3d& p, HeightfieldSdfSample& s) {
  static const Eigen::Vector3d kDirections[4] = {
      -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitY()};
  s.value = -v.d;
  s.gradient = kDirections[v.side];
  s.closest = p + v.d * kDirections[v.side];
  s.cell = -1;
}

HeightfieldSdfSample not_a_number_sample() {
  HeightfieldSdfSample s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.value = nan;
  s.gradient.setConstant(nan);
  s.closest.setConstant(nan);
  return s;
}

void check_region(const Heightfield& hf, const HeightfieldCellRect& r) {
  if (r.empty() || r.i_begin < 0 || r.j_begin < 0 || r.i_end > hf.nx || r.j_end > hf.ny) {
    throw std::invalid_argument("HeightfieldSignedDistance: region [" + std::to_string(r.i_begin) +
                                ", " + std::to_string(r.i_end) + ") x [" +
                                std::to_string(r.j_begin) + ", " + std::to_string(r.j_end) +
                                ") must be a non-empty cell rectangle inside the " +
                                std::to_string(hf.nx) + " x " + std::to_string(hf.ny) + " grid");
  }
}

// Runs fn(k) for every point k: in place for small batches (a task costs more than they do),
// else in parallel. Points are independent, so the split does not change any result.
template <typename Fn>
void for_each_point(std::size_t count, const Fn& fn) {
  if (count < 2 * kParallelGrain) {
    for (std::size_t k = 0; k < count; ++k) fn(k);
    return;
  }
  parallel_for_unless_serial(tbb::blocked_range<std::size_t>(0, count, kParallelGrain),
                             [&](const tbb::blocked_range<std::size_t>& r) {
                               for (std::size_t k = r.begin(); k != r.end(); ++k) fn(k);
                             });
}

}  // namespace

HeightfieldSignedDistance::HeightfieldSignedDistance(const Heightfield& heightfield)
    : hf_(heightfield) {
  hf_.validate("HeightfieldSignedDistance");
  bound_ = std::make_shared<const HeightfieldDistanceBound>(hf_);
  set_distance_bound(bound_);
  x0_ = hf_.min_point.x() - 0.5 * hf_.dx;
  y0_ = hf_.min_point.y() - 0.5 * hf_.dx;
  Level base;
  base.nx = hf_.nx;
  base.ny = hf_.ny;
  base.block_width = hf_.dx;
  base.max_h = hf_.heights;
  base.min_h = hf_.heights;
  levels_.push_back(std::move(base));
  while (levels_.back().nx > 1 || levels_.back().ny > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.nx = (fine.nx + 1) / 2;
    coarse.ny = (fine.ny + 1) / 2;
    coarse.block_width = std::ldexp(hf_.dx, static_cast<int>(levels_.size()));
    coarse.max_h.assign(static_cast<size_t>(coarse.nx) * coarse.ny, -kInf);
    coarse.min_h.assign(static_cast<size_t>(coarse.nx) * coarse.ny, kInf);
    for (int i = 0; i < fine.nx; ++i) {
      for (int j = 0; j < fine.ny; ++j) {
        const size_t f = static_cast<size_t>(i) * fine.ny + j;
        const size_t c = static_cast<size_t>(i / 2) * coarse.ny + j / 2;
        coarse.max_h[c] = std::max(coarse.max_h[c], fine.max_h[f]);
        coarse.min_h[c] = std::min(coarse.min_h[c], fine.min_h[f]);
      }
    }
    levels_.push_back(std::move(coarse));
  }
}

std::size_t HeightfieldSignedDistance::memory_bytes() const {
  std::size_t bytes = hf_.heights.size() * sizeof(double);
  for (const Level& l : levels_) bytes += (l.max_h.size() + l.min_h.size()) * sizeof(double);
  return bytes;
}

HeightfieldCellRect HeightfieldSignedDistance::cells_overlapping(const Eigen::Vector2d& lo,
                                                                 const Eigen::Vector2d& hi) const {
  auto index = [](double v, double origin, double dx, int n) {
    const double f = std::floor((v - origin) / dx);
    return static_cast<int>(std::clamp(f, -1.0, static_cast<double>(n)));
  };
  HeightfieldCellRect r;
  r.i_begin = std::max(0, index(lo.x(), x0_, hf_.dx, hf_.nx));
  r.j_begin = std::max(0, index(lo.y(), y0_, hf_.dx, hf_.ny));
  r.i_end = std::min(hf_.nx, index(hi.x(), x0_, hf_.dx, hf_.nx) + 1);
  r.j_end = std::min(hf_.ny, index(hi.y(), y0_, hf_.dx, hf_.ny) + 1);
  return r;
}

template <bool kInside>
HeightfieldSdfSample HeightfieldSignedDistance::search(const Eigen::Vector3d& p,
                                                       const HeightfieldCellRect& region, int own_i,
                                                       int own_j, int hint_cell,
                                                       double max_distance) const {
  const double x = p.x(), y = p.y(), z = p.z();
  const double dx = hf_.dx;
  const int ny = hf_.ny;
  auto column = [&](int i, int j) {
    return Column{x0_ + i * dx, x0_ + (i + 1) * dx, y0_ + j * dx, y0_ + (j + 1) * dx,
                  hf_.heights[static_cast<size_t>(i) * ny + j]};
  };

  // Outside, a cap starts the search at its radius: nothing farther can matter.
  double best_d2 = kInside ? kInf : max_distance * max_distance;
  int best_i = -1, best_j = -1;  // -1: the air beyond the region (inside), or the cap
  VoidCandidate void_candidate{kInf, 0};
  if (kInside) {
    void_candidate = void_distance(x, y, x0_ + region.i_begin * dx, x0_ + region.i_end * dx,
                                   y0_ + region.j_begin * dx, y0_ + region.j_end * dx);
    best_d2 = void_candidate.d * void_candidate.d;
  }
  auto consider = [&](int i, int j) {
    const double d2 = column_distance2<kInside>(column(i, j), x, y, z);
    if (d2 < best_d2) {
      best_d2 = d2;
      best_i = i;
      best_j = j;
    }
  };

  if (hint_cell >= 0 && hint_cell < hf_.nx * ny) {
    const int hi = hint_cell / ny, hj = hint_cell % ny;
    if (hi >= region.i_begin && hi < region.i_end && hj >= region.j_begin && hj < region.j_end) {
      consider(hi, hj);
    }
  }

  // The 3 x 3 cells around the query settle almost every point near the surface.
  const int ia = std::max(own_i - 1, region.i_begin), ib = std::min(own_i + 1, region.i_end - 1);
  const int ja = std::max(own_j - 1, region.j_begin), jb = std::min(own_j + 1, region.j_end - 1);
  for (int i = ia; i <= ib; ++i) {
    for (int j = ja; j <= jb; ++j) consider(i, j);
  }
  // Every cell outside that window is at least this far away.
  double free_radius = kInf;
  if (own_i - 2 >= region.i_begin)
    free_radius = std::min(free_radius, x - (x0_ + (own_i - 1) * dx));
  if (own_i + 2 < region.i_end) free_radius = std::min(free_radius, x0_ + (own_i + 2) * dx - x);
  if (own_j - 2 >= region.j_begin)
    free_radius = std::min(free_radius, y - (y0_ + (own_j - 1) * dx));
  if (own_j + 2 < region.j_end) free_radius = std::min(free_radius, y0_ + (own_j + 2) * dx - y);
  const bool settled = free_radius >= 0.0 && best_d2 <= free_radius * free_radius;

  if (!settled) {
    // Depth-first descent of the height pyramid from the coarsest level whose blocks are at
    // least as wide as the current search radius, restricted to the disc of that radius.
    const int top = static_cast<int>(levels_.size()) - 1;
    const double radius = std::sqrt(best_d2);
    int start = 0;
    while (start < top && levels_[start].block_width < radius) ++start;

    struct Node {
      int level, i, j;
      double lb2;
    };
    Node stack[kMaxStack];
    int size = 0;

    // Lower bound on the squared distance to every column of block (level, bi, bj).
    auto block_bound = [&](int level, int bi, int bj, double& lb2) {
      const int ci0 = std::max(bi << level, region.i_begin);
      const int ci1 = std::min((bi + 1) << level, region.i_end);
      const int cj0 = std::max(bj << level, region.j_begin);
      const int cj1 = std::min((bj + 1) << level, region.j_end);
      if (ci0 >= ci1 || cj0 >= cj1) return false;
      const Level& l = levels_[level];
      const size_t k = static_cast<size_t>(bi) * l.ny + bj;
      const Column c{x0_ + ci0 * dx, x0_ + ci1 * dx, y0_ + cj0 * dx, y0_ + cj1 * dx,
                     kInside ? l.min_h[k] : l.max_h[k]};
      lb2 = column_distance2<kInside>(c, x, y, z);
      return lb2 < best_d2;
    };
    // Pushes nodes[0..n) so that the nearest is popped first.
    auto push_sorted = [&](Node* nodes, int n) {
      for (int a = 1; a < n; ++a) {  // insertion sort, descending bound (n <= 16)
        const Node key = nodes[a];
        int b = a - 1;
        for (; b >= 0 && nodes[b].lb2 < key.lb2; --b) nodes[b + 1] = nodes[b];
        nodes[b + 1] = key;
      }
      for (int k = 0; k < n; ++k) stack[size++] = nodes[k];
    };

    {
      const double block = levels_[start].block_width;
      const int bmax_i = (region.i_end - 1) >> start, bmin_i = region.i_begin >> start;
      const int bmax_j = (region.j_end - 1) >> start, bmin_j = region.j_begin >> start;
      int bi0 = bmin_i, bi1 = bmax_i, bj0 = bmin_j, bj1 = bmax_j;
      if (std::isfinite(radius)) {
        auto clamp_index = [](double v, int lo, int hi) {
          return static_cast<int>(
              std::clamp(std::floor(v), static_cast<double>(lo), static_cast<double>(hi)));
        };
        bi0 = clamp_index((x - radius - x0_) / block, bmin_i, bmax_i);
        bi1 = clamp_index((x + radius - x0_) / block, bmin_i, bmax_i);
        bj0 = clamp_index((y - radius - y0_) / block, bmin_j, bmax_j);
        bj1 = clamp_index((y + radius - y0_) / block, bmin_j, bmax_j);
      }
      Node first[16];
      int n = 0;
      for (int bi = bi0; bi <= bi1; ++bi) {
        for (int bj = bj0; bj <= bj1; ++bj) {
          double lb2;
          if (!block_bound(start, bi, bj, lb2)) continue;
          if (n == 16) {  // only when the top level has more blocks; flush unsorted
            for (int k = 0; k < n; ++k) stack[size++] = first[k];
            n = 0;
          }
          first[n++] = Node{start, bi, bj, lb2};
        }
      }
      push_sorted(first, n);
    }

    while (size > 0) {
      const Node node = stack[--size];
      if (node.lb2 >= best_d2) continue;
      if (node.level == 0) {  // a cell: its bound is its exact distance
        best_d2 = node.lb2;
        best_i = node.i;
        best_j = node.j;
        continue;
      }
      const int child_level = node.level - 1;
      const Level& l = levels_[child_level];
      Node children[4];
      int n = 0;
      for (int a = 0; a < 2; ++a) {
        const int ci = 2 * node.i + a;
        if (ci >= l.nx) continue;
        for (int b = 0; b < 2; ++b) {
          const int cj = 2 * node.j + b;
          if (cj >= l.ny) continue;
          double lb2;
          if (!block_bound(child_level, ci, cj, lb2)) continue;
          if (child_level == 0) {
            best_d2 = lb2;
            best_i = ci;
            best_j = cj;
          } else {
            children[n++] = Node{child_level, ci, cj, lb2};
          }
        }
      }
      push_sorted(children, n);
    }
  }

  HeightfieldSdfSample s;
  if (best_i < 0) {
    if (kInside) {
      finish_void(void_candidate, p, s);
    } else {  // nothing nearer than the cap (infinite only if there were no terrain)
      s.value = max_distance;
      s.gradient = Eigen::Vector3d::Zero();
      s.closest = p;
    }
    return s;
  }
  finish_column<kInside>(column(best_i, best_j), p, best_d2, s);
  s.cell = best_i * ny + best_j;
  return s;
}

HeightfieldSdfSample HeightfieldSignedDistance::sample_in_region(const Eigen::Vector3d& p,
                                                                 const HeightfieldCellRect& region,
                                                                 int hint_cell) const {
  return sample_impl(p, region, hint_cell, kInf);
}

HeightfieldSdfSample HeightfieldSignedDistance::sample_capped(const Eigen::Vector3d& p,
                                                              double max_distance,
                                                              int hint_cell) const {
  return sample_impl(p, full_grid(), hint_cell, max_distance);
}

void HeightfieldSignedDistance::query_capped(const Eigen::Vector3d* points, std::size_t count,
                                             double max_distance, double* values,
                                             Eigen::Vector3d* gradients) const {
  if (!(max_distance > 0.0)) {
    throw std::invalid_argument(
        "HeightfieldSignedDistance::query_capped: max_distance must be "
        "positive, got " +
        std::to_string(max_distance));
  }
  for_each_point(count, [&](std::size_t k) {
    const HeightfieldSdfSample s = sample_capped(points[k], max_distance);
    values[k] = s.value;
    if (gradients) gradients[k] = s.gradient;
  });
}

HeightfieldSdfSample HeightfieldSignedDistance::sample_impl(const Eigen::Vector3d& p,
                                                            const HeightfieldCellRect& region,
                                                            int hint_cell,
                                                            double max_distance) const {
  if (!p.allFinite()) return not_a_number_sample();
  // Clamped before the cast so that far-away points cannot overflow an int.
  const double fi =
      std::clamp(std::floor((p.x() - x0_) / hf_.dx), static_cast<double>(region.i_begin - 1),
                 static_cast<double>(region.i_end));
  const double fj =
      std::clamp(std::floor((p.y() - y0_) / hf_.dx), static_cast<double>(region.j_begin - 1),
                 static_cast<double>(region.j_end));
  const int own_i = static_cast<int>(fi), own_j = static_cast<int>(fj);
  const bool over_region = own_i >= region.i_begin && own_i < region.i_end &&
                           own_j >= region.j_begin && own_j < region.j_end;
  if (over_region && p.z() <= hf_.height(own_i, own_j)) {
    return search<true>(p, region, own_i, own_j, hint_cell, max_distance);
  }
  return search<false>(p, region, own_i, own_j, hint_cell, max_distance);
}

HeightfieldSdfSample HeightfieldSignedDistance::sample(const Eigen::Vector3d& p,
                                                       int hint_cell) const {
  HeightfieldSdfSample s;
  if (bound_->plain_column(p, &s.value, &s.gradient, &s.cell)) {
    s.closest = Eigen::Vector3d(p.x(), p.y(), hf_.heights[s.cell]);
    return s;
  }
  return sample_in_region(p, full_grid(), hint_cell);
}

void HeightfieldSignedDistance::query(const Eigen::Vector3d* points, std::size_t count,
                                      double* values, Eigen::Vector3d* gradients) const {
  for_each_point(count, [&](std::size_t k) {
    const HeightfieldSdfSample s = sample(points[k]);
    values[k] = s.value;
    if (gradients) gradients[k] = s.gradient;
  });
}

void HeightfieldSignedDistance::query_in_region(const HeightfieldCellRect& region,
                                                const Eigen::Vector3d* points, std::size_t count,
                                                double* values, Eigen::Vector3d* gradients) const {
  check_region(hf_, region);
  for_each_point(count, [&](std::size_t k) {
    const HeightfieldSdfSample s = sample_in_region(points[k], region);
    values[k] = s.value;
    if (gradients) gradients[k] = s.gradient;
  });
}

void HeightfieldSignedDistance::query_with_hints(const Eigen::Vector3d* points, std::size_t count,
                                                 double* values, Eigen::Vector3d* gradients,
                                                 int* hint_cells) const {
  for_each_point(count, [&](std::size_t k) {
    const HeightfieldSdfSample s = sample(points[k], hint_cells[k]);
    values[k] = s.value;
    if (gradients) gradients[k] = s.gradient;
    hint_cells[k] = s.cell;
  });
}

HeightfieldSdfSample heightfield_sdf_brute_force(const Heightfield& hf, const Eigen::Vector3d& p,
                                                 const HeightfieldCellRect* region_or_null) {
  const HeightfieldCellRect region =
      region_or_null ? *region_or_null : HeightfieldCellRect{0, 0, hf.nx, hf.ny};
  check_region(hf, region);
  if (!p.allFinite()) return not_a_number_sample();
  const double x0 = hf.min_point.x() - 0.5 * hf.dx, y0 = hf.min_point.y() - 0.5 * hf.dx;
  auto column = [&](int i, int j) {
    return Column{x0 + i * hf.dx, x0 + (i + 1) * hf.dx, y0 + j * hf.dx, y0 + (j + 1) * hf.dx,
                  hf.height(i, j)};
  };
  // p is in the (closed) solid exactly when its distance to the solid is zero.
  double out_d2 = kInf;
  int oi = -1, oj = -1;
  for (int i = region.i_begin; i < region.i_end; ++i) {
    for (int j = region.j_begin; j < region.j_end; ++j) {
      const double d2 = column_distance2<false>(column(i, j), p.x(), p.y(), p.z());
      if (d2 < out_d2) {
        out_d2 = d2;
        oi = i;
        oj = j;
      }
    }
  }
  HeightfieldSdfSample s;
  if (out_d2 > 0.0) {
    finish_column<false>(column(oi, oj), p, out_d2, s);
    s.cell = oi * hf.ny + oj;
    return s;
  }
  const VoidCandidate v =
      void_distance(p.x(), p.y(), x0 + region.i_begin * hf.dx, x0 + region.i_end * hf.dx,
                    y0 + region.j_begin * hf.dx, y0 + region.j_end * hf.dx);
  double in_d2 = v.d * v.d;
  int ii = -1, ij = -1;
  for (int i = region.i_begin; i < region.i_end; ++i) {
    for (int j = region.j_begin; j < region.j_end; ++j) {
      const double d2 = column_distance2<true>(column(i, j), p.x(), p.y(), p.z());
      if (d2 < in_d2) {
        in_d2 = d2;
        ii = i;
        ij = j;
      }
    }
  }
  if (ii < 0) {
    finish_void(v, p, s);
    return s;
  }
  finish_column<true>(column(ii, ij), p, in_d2, s);
  s.cell = ii * hf.ny + ij;
  return s;
}

}  // namespace motionopt
