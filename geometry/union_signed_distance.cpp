#include "geometry/union_signed_distance.h"

#include <algorithm>
#include <stdexcept>

namespace motionopt {

UnionSignedDistance::UnionSignedDistance(std::vector<std::shared_ptr<const SignedDistance>> members,
                                         std::string name)
    : members_(std::move(members)), name_(std::move(name)) {
  if (members_.empty())
    throw std::invalid_argument("UnionSignedDistance '" + name_ + "': no members");
  for (const auto& m : members_)
    if (!m) throw std::invalid_argument("UnionSignedDistance '" + name_ + "': a null member");
}

UnionSignedDistance::UnionSignedDistance(
    std::vector<std::shared_ptr<const SignedDistance>> members,
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes, std::string name)
    : UnionSignedDistance(std::move(members), std::move(name)) {
  if (boxes.size() != members_.size())
    throw std::invalid_argument("UnionSignedDistance '" + name_ +
                                "': " + std::to_string(boxes.size()) + " boxes for " +
                                std::to_string(members_.size()) + " members");
  boxes_ = std::move(boxes);
}

void UnionSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                                Eigen::Vector3d* gradients) const {
  members_[0]->query(points, count, values, gradients);
  // Member by member over chunks, so each answers batches (its warm starts work); with boxes,
  // only the points its box does not rule out.
  constexpr std::size_t kChunk = 256;
  double v[kChunk];
  Eigen::Vector3d g[kChunk], asked[kChunk];
  std::size_t index[kChunk];
  for (std::size_t m = 1; m < members_.size(); ++m)
    for (std::size_t begin = 0; begin < count; begin += kChunk) {
      const std::size_t n = std::min(kChunk, count - begin);
      std::size_t used = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = begin + k;
        if (!boxes_.empty()) {
          const Eigen::Vector3d& p = points[i];
          const double gap =
              (boxes_[m].first - p).cwiseMax(p - boxes_[m].second).cwiseMax(0.0).norm();
          // Outside its box a member's value is at least the gap; inside it, anything.
          // (False for NaN: a non-finite point is asked.)
          if (gap > 0.0 && gap >= values[i]) continue;
        }
        index[used] = i;
        asked[used++] = points[i];
      }
      if (used == 0) continue;
      members_[m]->query(asked, used, v, gradients ? g : nullptr);
      for (std::size_t k = 0; k < used; ++k)
        // A NaN (a non-finite point) stays NaN: every member answers it with NaN.
        if (v[k] < values[index[k]]) {
          values[index[k]] = v[k];
          if (gradients) gradients[index[k]] = g[k];
        }
    }
}

std::size_t UnionSignedDistance::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& m : members_) bytes += m->memory_bytes();
  return bytes;
}

std::string UnionSignedDistance::report() const {
  std::string text;
  for (const auto& m : members_) {
    const std::string r = m->report();
    if (r.empty()) continue;
    if (!text.empty()) text += "; ";
    text += r;
  }
  return text;
}

}  // namespace motionopt
