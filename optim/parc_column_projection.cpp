#include "optim/parc_column_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motionopt {
namespace {

// Box SDF (Inigo Quilez's sdBox, as PARC's geom_util): |max(q, 0)| + min(max_k q_k, 0),
// q = |p - c| - h. Gradient: outside (max(q,0)/|max(q,0)|) * sign; inside the axis of the
// largest q_k (first on ties).
double box_sdf(const Vec3& p, const Vec3& centre, const Vec3& half, Vec3* g) {
  const Vec3 d = p - centre;
  const Vec3 q = d.cwiseAbs() - half;
  const Vec3 qp = q.cwiseMax(0.0);
  const double outside = qp.norm();
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (q[i] > q[k]) k = i;
  const double inside = std::min(q[k], 0.0);
  if (g) {
    g->setZero();
    if (outside > 0.0) {
      for (int i = 0; i < 3; ++i) (*g)[i] = qp[i] / outside * (d[i] >= 0 ? 1.0 : -1.0);
    } else if (q[k] < 0.0) {
      (*g)[k] = d[k] >= 0 ? 1.0 : -1.0;
    }
  }
  return outside + inside;
}

}  // namespace

double parc_column_sdf(const Heightfield& hf, const Vec3& p, Vec3* gradient) {
  double lowest = std::numeric_limits<double>::infinity();
  for (double h : hf.heights) lowest = std::min(lowest, h);
  const double base_z = lowest - 10.0;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_g = Vec3::UnitZ();
  const double half_dx = 0.5 * hf.dx;
  for (int i = 0; i < hf.nx; ++i) {
    const double cx = hf.min_point.x() + i * hf.dx;
    const double gap_x = std::max(0.0, std::abs(p.x() - cx) - half_dx);
    if (gap_x > best) continue;  // cannot beat the current minimum
    for (int j = 0; j < hf.ny; ++j) {
      const double cy = hf.min_point.y() + j * hf.dx;
      const double gap_y = std::max(0.0, std::abs(p.y() - cy) - half_dx);
      if (std::hypot(gap_x, gap_y) > best) continue;
      const double h = hf.height(i, j);
      const Vec3 centre(cx, cy, 0.5 * (h + base_z));
      const Vec3 half(half_dx, half_dx, 0.5 * (h - base_z));
      Vec3 g;
      const double v = box_sdf(p, centre, half, gradient ? &g : nullptr);
      if (v < best) {  // torch.min: first index on ties
        best = v;
        best_g = g;
      }
    }
  }
  if (gradient) *gradient = best_g;
  return best;
}

Vec3 parc_project_point(const Heightfield& hf, const Vec3& start, int steps, double lr) {
  Vec3 p = start;
  for (int s = 0; s < steps; ++s) {
    Vec3 g;
    const double phi = parc_column_sdf(hf, p, &g);
    p -= lr * 2.0 * phi * g;
  }
  return p;
}

}  // namespace motionopt
