#include "geometry/winding_number.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace motionopt {
namespace {

constexpr int kLeafSize = 8;
constexpr double kInvFourPi = 0.25 / M_PI;

// Solid angle of the triangle spanned by directions a, b, c from the viewer.
double solid_angle_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double det = a.dot(b.cross(c));
  const double denom = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(det, denom);
}

}  // namespace

double triangle_solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return solid_angle_of(a - p, b - p, c - p);
}

WindingNumber::WindingNumber(const TriangleMesh& mesh,
                             std::vector<std::array<int, 2>> curtain_edges, double beta)
    : beta_(beta) {
  if (!(beta > 0.0))
    throw std::invalid_argument("winding number of mesh '" + mesh.source +
                                "': beta must be > 0, got " + std::to_string(beta));
  const int nv = static_cast<int>(mesh.vertices.size());
  auto check = [&](int index) {
    if (index < 0 || index >= nv)
      throw std::invalid_argument("winding number of mesh '" + mesh.source +
                                  "': a triangle or rim edge indexes vertex " +
                                  std::to_string(index) + " of " + std::to_string(nv));
  };
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) check(t[k]);
  for (const auto& e : curtain_edges) {
    check(e[0]);
    check(e[1]);
    curtains_.push_back(mesh.vertices[e[1]]);
    curtains_.push_back(mesh.vertices[e[0]]);
  }
  const int nt = static_cast<int>(mesh.triangles.size());
  if (nt == 0) return;
  std::vector<int> order(nt);
  std::vector<Eigen::Vector3d> centroids(nt);
  for (int t = 0; t < nt; ++t) {
    order[t] = t;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    centroids[t] = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * (nt / kLeafSize + 1));
  build(order, centroids, 0, nt, mesh);
  corners_.reserve(3 * nt);
  for (int t : order)
    for (int k = 0; k < 3; ++k) corners_.push_back(mesh.vertices[mesh.triangles[t][k]]);
}

int WindingNumber::build(std::vector<int>& order, std::vector<Eigen::Vector3d>& centroids,
                         int begin, int end, const TriangleMesh& mesh) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.begin = begin;
  node.end = end;
  // Moments about the area-weighted centroid; a node of zero area uses the plain centroid.
  double area = 0.0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero(), plain = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d centroid_box;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3i& t = mesh.triangles[order[i]];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const double twice_area = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    area += twice_area;
    weighted += twice_area * centroids[order[i]];
    plain += centroids[order[i]];
    centroid_box.extend(centroids[order[i]]);
  }
  node.center =
      area > 0.0 ? Eigen::Vector3d(weighted / area) : Eigen::Vector3d(plain / (end - begin));
  node.normal_sum.setZero();
  node.quad_u.setZero();
  node.moment.setZero();
  for (Eigen::Matrix3d& q : node.quad) q.setZero();
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3i& t = mesh.triangles[order[i]];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    node.normal_sum += n;
    node.moment += n * (centroids[order[i]] - node.center).transpose();
    // Mean of d d^T over a triangle: (sum d_k d_k^T + (sum d_k)(sum d_k)^T) / 12.
    Eigen::Matrix3d mean_ddt = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum_d = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = mesh.vertices[t[k]] - node.center;
      mean_ddt += d * d.transpose();
      sum_d += d;
    }
    mean_ddt = (mean_ddt + sum_d * sum_d.transpose()) / 12.0;
    for (int c = 0; c < 3; ++c) node.quad[c] += n[c] * mean_ddt;
    for (int k = 0; k < 3; ++k)
      node.radius = std::max(node.radius, (mesh.vertices[t[k]] - node.center).norm());
  }
  for (int c = 0; c < 3; ++c) {
    node.quad_u += node.quad[c].row(c).transpose();
    node.quad_t[c] = node.quad[c].trace();
  }
  if (end - begin > kLeafSize) {
    int axis;
    (centroid_box.max() - centroid_box.min()).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    // Ties broken by triangle index: the same mesh always gives the same tree.
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int x, int y) {
                       const double cx = centroids[x][axis], cy = centroids[y][axis];
                       return cx < cy || (cx == cy && x < y);
                     });
    node.left = build(order, centroids, begin, mid, mesh);
    node.right = build(order, centroids, mid, end, mesh);
  }
  nodes_[index] = node;
  return index;
}

double WindingNumber::curtain_sum(const Eigen::Vector3d& p) const {
  double sum = 0.0;
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  for (std::size_t i = 0; i < curtains_.size(); i += 2)
    sum += solid_angle_of(curtains_[i] - p, curtains_[i + 1] - p, down);
  return sum;
}

double WindingNumber::operator()(const Eigen::Vector3d& p) const {
  double sum = curtain_sum(p);
  if (nodes_.empty()) return sum * kInvFourPi;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const Eigen::Vector3d y = node.center - p;
    const double r2 = y.squaredNorm();
    if (r2 > beta_ * beta_ * node.radius * node.radius) {
      // Far: the node's sum of n . g(x - p), g(y) = y / |y|^3, Taylor-expanded in
      // d = x - center to second order: N . g + sum_ij M_ij dg_i/dy_j
      // + 1/2 sum_ijk Q_ijk d2g_i/dy_j dy_k, with dg_i/dy_j = delta_ij / r^3 - 3 y_i y_j / r^5
      // and d2g_i/dy_j dy_k = -3 (delta_ij y_k + delta_ik y_j + delta_jk y_i) / r^5
      // + 15 y_i y_j y_k / r^7.
      const double r = std::sqrt(r2);
      const double inv_r3 = 1.0 / (r2 * r);
      const double inv_r5 = inv_r3 / r2;
      const double inv_r7 = inv_r5 / r2;
      const double yqy = y.x() * y.dot(node.quad[0] * y) + y.y() * y.dot(node.quad[1] * y) +
                         y.z() * y.dot(node.quad[2] * y);
      sum += node.normal_sum.dot(y) * inv_r3 + node.moment.trace() * inv_r3 -
             3.0 * y.dot(node.moment * y) * inv_r5 +
             0.5 * (-3.0 * (2.0 * node.quad_u.dot(y) + node.quad_t.dot(y)) * inv_r5 +
                    15.0 * yqy * inv_r7);
      continue;
    }
    if (node.left < 0) {
      for (int t = node.begin; t < node.end; ++t)
        sum +=
            solid_angle_of(corners_[3 * t] - p, corners_[3 * t + 1] - p, corners_[3 * t + 2] - p);
      continue;
    }
    // Depth is ~log2(triangles / 8), so 128 entries never overflow.
    stack[top++] = node.right;
    stack[top++] = node.left;
  }
  return sum * kInvFourPi;
}

double WindingNumber::exact(const Eigen::Vector3d& p) const {
  double sum = curtain_sum(p);
  for (std::size_t t = 0; t < corners_.size(); t += 3)
    sum += solid_angle_of(corners_[t] - p, corners_[t + 1] - p, corners_[t + 2] - p);
  return sum * kInvFourPi;
}

std::size_t WindingNumber::memory_bytes() const {
  return corners_.size() * sizeof(Eigen::Vector3d) + curtains_.size() * sizeof(Eigen::Vector3d) +
         nodes_.size() * sizeof(Node);
}

}  // namespace motionopt
