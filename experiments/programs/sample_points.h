// Query points for accuracy and speed measurements: near a terrain's surface, reproducible.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/signed_distance.h"
#include "geometry/terrain.h"

namespace motionopt::experiments {

// A small, fully specified generator (splitmix64) so that samples are the same on every
// standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform() { return (next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  Eigen::Vector3d unit_vector();

 private:
  std::uint64_t state_;
};

// `count` points whose reference distance lies in [min_phi, max_phi], drawn as
// area-weighted surface samples pushed a random distance (0 to max(|min_phi|, max_phi))
// in a random direction. Points closer than `margin` metres to the sides or floor of the
// mesh's bounding box are dropped: there a heightfield's blocky mesh has walls and a floor
// the heightfield itself does not have. May return fewer points when the surface offers
// too few (after 50 rounds).
std::vector<Eigen::Vector3d> sample_points_near_surface(const Terrain& terrain,
                                                        const SignedDistance& reference,
                                                        int count, double min_phi,
                                                        double max_phi, std::uint64_t seed,
                                                        double margin = 1.05);

// The same points in Morton (Z-curve) order, as a motion's queries come: spatially coherent.
std::vector<Eigen::Vector3d> morton_ordered(const std::vector<Eigen::Vector3d>& points);

}  // namespace motionopt::experiments
