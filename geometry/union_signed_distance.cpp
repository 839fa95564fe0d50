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

void UnionSignedDistance::query(const Eigen::Vector3d* points, std::size_t count, double* values,
                                Eigen::Vector3d* gradients) const {
  members_[0]->query(points, count, values, gradients);
  // Member by member over chunks, so each answers batches (its warm starts work).
  constexpr std::size_t kChunk = 256;
  double v[kChunk];
  Eigen::Vector3d g[kChunk];
  for (std::size_t m = 1; m < members_.size(); ++m)
    for (std::size_t begin = 0; begin < count; begin += kChunk) {
      const std::size_t n = std::min(kChunk, count - begin);
      members_[m]->query(points + begin, n, v, gradients ? g : nullptr);
      for (std::size_t k = 0; k < n; ++k)
        // A NaN (a non-finite point) stays NaN: every member answers it with NaN.
        if (v[k] < values[begin + k]) {
          values[begin + k] = v[k];
          if (gradients) gradients[begin + k] = g[k];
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
