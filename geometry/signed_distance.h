// One question the optimizer asks ~100k times per iteration: the signed distance phi of
// world points to the terrain (negative inside the solid) and its gradient.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "geometry/distance_bound.h"

namespace motionopt {

class SignedDistance {
 public:
  virtual ~SignedDistance() = default;
  // Values and gradients for `count` world points. `gradients` may be null (values only).
  // Thread-safe: may be called concurrently from many threads on disjoint outputs;
  // deterministic (a point's result does not depend on the batch it comes in). A point with a
  // NaN or infinite coordinate gets NaN value and gradient.
  virtual void query(const Eigen::Vector3d* points, std::size_t count, double* values,
                     Eigen::Vector3d* gradients) const = 0;
  // Backend name as used in configs: "heightfield", "vdb", "mesh-exact", "embree",
  // "primitives".
  virtual std::string name() const = 0;
  // Bytes held by the backend's acceleration structures (for benchmarks).
  virtual std::size_t memory_bytes() const = 0;
  // How the backend read its input, when worth saying (a mesh's open parts, flipped
  // components, faces inside others: geometry/solid_mesh.h); one line, empty otherwise.
  virtual std::string report() const { return {}; }

  double value(const Eigen::Vector3d& p) const {
    double v;
    query(&p, 1, &v, nullptr);
    return v;
  }

  // query() with warm starts: hints[k] (-1: none) is what this backend returned for a point
  // nearby before; it only speeds the search (values do not depend on it) and is overwritten
  // with the new hint. Backends without warm starts ignore it.
  virtual void query_with_hints(const Eigen::Vector3d* points, std::size_t count, double* values,
                                Eigen::Vector3d* gradients, int* hints) const {
    (void)hints;
    query(points, count, values, gradients);
  }
  // True when values are 1-Lipschitz (the terrain's exact SDF, or a minimum of exact SDFs of
  // solids), so that a value computed once bounds the values nearby.
  virtual bool exact() const { return false; }
  // min(|value|, cap) of query() for points lying close together (one leaf of a grid), where
  // the backend finds it much cheaper than the signed value and the sign is constant on the
  // open ball of radius |value| around each point (so a caller may carry a sign from a point
  // to its neighbours). Returns false, writing nothing, where it has no such shortcut.
  virtual bool unsigned_distances(const Eigen::Vector3d* points, std::size_t count, double cap,
                                  double* distances) const {
    (void)points, (void)count, (void)cap, (void)distances;
    return false;
  }

  // Cheap conservative bounds on this terrain's phi for skipping queries
  // (geometry/distance_bound.h); null when none is known.
  const DistanceBound* distance_bound() const { return distance_bound_.get(); }
  void set_distance_bound(std::shared_ptr<const DistanceBound> bound) {
    distance_bound_ = std::move(bound);
  }

 private:
  std::shared_ptr<const DistanceBound> distance_bound_;
};

}  // namespace motionopt
