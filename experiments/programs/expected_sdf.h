// The solid a sloppy or damaged file means (tests/common/sloppy_meshes.h) as a SignedDistance:
// the reference the experiment programs measure the backends and judge motions against on
// those files. Brute force over the faces (the files are small); gradients by central
// differences, which are exact to about 1e-9 away from the medial surfaces.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "geometry/signed_distance.h"
#include "tests/common/sloppy_meshes.h"

namespace motionopt::experiments {

class ExpectedSignedDistance final : public SignedDistance {
 public:
  explicit ExpectedSignedDistance(testing::SloppyMesh mesh) : mesh_(std::move(mesh)) {}

  void query(const Eigen::Vector3d* points, std::size_t count, double* values,
             Eigen::Vector3d* gradients) const override {
    constexpr double kStep = 1e-6;
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d& p = points[i];
      if (!p.allFinite()) {
        values[i] = std::nan("");
        if (gradients) gradients[i].setConstant(std::nan(""));
        continue;
      }
      values[i] = testing::expected_signed_distance(mesh_, p);
      if (!gradients) continue;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d step = Eigen::Vector3d::Zero();
        step[k] = kStep;
        gradients[i][k] = (testing::expected_signed_distance(mesh_, p + step) -
                           testing::expected_signed_distance(mesh_, p - step)) /
                          (2 * kStep);
      }
    }
  }
  std::string name() const override { return "expected"; }
  std::size_t memory_bytes() const override { return 0; }
  const testing::SloppyMesh& mesh() const { return mesh_; }

 private:
  testing::SloppyMesh mesh_;
};

}  // namespace motionopt::experiments
