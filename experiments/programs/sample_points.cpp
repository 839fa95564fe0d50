#include "experiments/programs/sample_points.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "geometry/primitive_sampling.h"

namespace motionopt::experiments {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

Eigen::Vector3d Rng::unit_vector() {
  const double z = uniform(-1.0, 1.0);
  const double a = uniform(0.0, 2.0 * M_PI);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(a), r * std::sin(a), z};
}

std::vector<Eigen::Vector3d> sample_points_near_surface(const Terrain& terrain,
                                                        const SignedDistance& reference,
                                                        int count, double min_phi,
                                                        double max_phi, std::uint64_t seed,
                                                        double margin) {
  const auto& vertices = terrain.mesh.vertices;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double reach = std::max(std::abs(min_phi), max_phi);
  Rng rng(seed);
  std::vector<Eigen::Vector3d> kept;
  for (int round = 0; round < 50 && static_cast<int>(kept.size()) < count; ++round) {
    const int batch = 2 * (count - static_cast<int>(kept.size())) + 64;
    const auto surface = sample_mesh_surface(terrain.mesh, batch, seed * 1000003ull + round);
    std::vector<Eigen::Vector3d> candidates;
    candidates.reserve(surface.size());
    for (const auto& s : surface) {
      const Eigen::Vector3d p = s + rng.uniform(0.0, reach) * rng.unit_vector();
      if (p.x() < lo.x() + margin || p.x() > hi.x() - margin || p.y() < lo.y() + margin ||
          p.y() > hi.y() - margin || p.z() < lo.z() + margin) {
        continue;
      }
      candidates.push_back(p);
    }
    std::vector<double> phi(candidates.size());
    reference.query(candidates.data(), candidates.size(), phi.data(), nullptr);
    for (size_t i = 0; i < candidates.size() && static_cast<int>(kept.size()) < count; ++i) {
      if (phi[i] >= min_phi && phi[i] <= max_phi) kept.push_back(candidates[i]);
    }
  }
  return kept;
}

namespace {
std::uint64_t spread_bits(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}
}  // namespace

std::vector<Eigen::Vector3d> morton_ordered(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return {};
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d scale =
      (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-9)).cwiseInverse() * 2097151.0;
  std::vector<std::pair<std::uint64_t, size_t>> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = (points[i] - lo).cwiseProduct(scale);
    keys[i] = {spread_bits(static_cast<std::uint64_t>(q.x())) |
                   spread_bits(static_cast<std::uint64_t>(q.y())) << 1 |
                   spread_bits(static_cast<std::uint64_t>(q.z())) << 2,
               i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& k : keys) out.push_back(points[k.second]);
  return out;
}

}  // namespace motionopt::experiments
