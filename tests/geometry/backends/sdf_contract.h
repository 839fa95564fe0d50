// Checks of the SignedDistance contract (geometry/signed_distance.h) shared by the backend
// test programs.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "geometry/signed_distance.h"

namespace motionopt::testing {

// Points with a NaN or infinite coordinate get NaN value and gradient (a NaN point from NaN
// parameters must not read as a distance); the finite point in the same batch is answered
// as it is alone.
inline void expect_nan_at_non_finite_points(const SignedDistance& sdf,
                                            const Eigen::Vector3d& finite_point) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d points[] = {{finite_point.x(), nan, finite_point.z()},
                                    finite_point,
                                    {inf, finite_point.y(), finite_point.z()},
                                    {finite_point.x(), finite_point.y(), -inf}};
  double values[4];
  Eigen::Vector3d gradients[4];
  sdf.query(points, 4, values, gradients);
  for (int k : {0, 2, 3}) {
    EXPECT_TRUE(std::isnan(values[k])) << points[k].transpose() << ": " << values[k];
    EXPECT_TRUE(gradients[k].array().isNaN().all())
        << points[k].transpose() << ": " << gradients[k].transpose();
  }
  EXPECT_EQ(values[1], sdf.value(finite_point));
}

}  // namespace motionopt::testing
