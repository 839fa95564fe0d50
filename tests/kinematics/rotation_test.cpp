#include "kinematics/rotation.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/common/finite_difference.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Rotation by the exp map delta (no cut-off): for perturbing rotations in tests.
Quat small_rotation(const Vec3& delta) {
  const double angle = delta.norm();
  if (angle == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, delta / angle));
}

double rotation_distance(const Quat& a, const Quat& b) { return a.angularDistance(b); }

TEST(WrapAngle, KeepsInsideAndWrapsOutside) {
  EXPECT_EQ(wrap_angle(1.0), 1.0);
  EXPECT_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(kPi + 0.5), -kPi + 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi - 0.5), kPi - 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-13.0), -13.0 + 4 * kPi, 1e-12);
}

TEST(ExpMap, RoundTripsBelowPi) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> radius(1e-3, kPi - 1e-6);
  for (int i = 0; i < 200; ++i) {
    const Vec3 omega = random_direction(rng) * radius(rng);
    const Quat q = quat_from_exp_map(omega);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_LT((exp_map_from_quat(q) - omega).norm(), 1e-12) << omega.transpose();
    EXPECT_LT(rotation_distance(q, Quat(Eigen::AngleAxisd(omega.norm(), omega.normalized()))),
              1e-12);
  }
}

TEST(ExpMap, WrapsAnglesAbovePi) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> radius(kPi + 1e-3, 3 * kPi);
  for (int i = 0; i < 200; ++i) {
    const Vec3 u = random_direction(rng);
    const double r = radius(rng);
    const Quat q = quat_from_exp_map(u * r);
    // Same rotation as the unwrapped exp map, stored with w >= 0.
    EXPECT_LT(rotation_distance(q, Quat(Eigen::AngleAxisd(r, u))), 1e-12);
    EXPECT_GE(q.w(), 0.0);
    // Back: the wrapped angle, flipped to [0, pi] along the opposite axis when negative.
    const double wrapped = wrap_angle(r);
    const Vec3 back = exp_map_from_quat(q);
    EXPECT_LT((back - u * wrapped).norm(), 1e-9) << r;
    EXPECT_LE(back.norm(), kPi + 1e-12);
  }
}

TEST(ExpMap, IdentityInsideTheCutOff) {
  const Vec3 u = Vec3(1, 2, 3).normalized();
  EXPECT_EQ(quat_from_exp_map(u * 5e-6).coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(quat_from_exp_map(u * kSmallAngle).coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(quat_from_exp_map(u * (2 * kPi + 5e-6)).coeffs(), Quat::Identity().coeffs());
  EXPECT_NE(quat_from_exp_map(u * 2e-5).coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(quat_from_exp_map_jacobian(u * 5e-6), (Eigen::Matrix<double, 4, 3>::Zero()));
  EXPECT_EQ(quat_from_exp_map_jacobian(u * (2 * kPi - 5e-6)),
            (Eigen::Matrix<double, 4, 3>::Zero()));
  EXPECT_EQ(exp_map_from_quat(Quat::Identity()), Vec3::Zero());
}

TEST(ExpMap, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  for (double radius : {1e-3, 0.5, 2.0, kPi - 1e-4, kPi + 1e-4, 4.0, 2 * kPi - 0.01, 8.0}) {
    SCOPED_TRACE(radius);
    const Vec3 omega = random_direction(rng) * radius;
    const Eigen::Matrix<double, 4, 3> jacobian = quat_from_exp_map_jacobian(omega);
    for (int row = 0; row < 4; ++row) {
      auto component = [row](const Eigen::VectorXd& x) {
        return quat_from_exp_map(Vec3(x[0], x[1], x[2])).coeffs()[row];
      };
      testing::FiniteDifferenceOptions options;
      options.step = std::min(1e-5, radius * 1e-2);
      EXPECT_TRUE(testing::check_gradient(component, Eigen::VectorXd(omega),
                                          Eigen::VectorXd(jacobian.row(row).transpose()), options))
          << "row " << row;
    }
  }
}

TEST(ExpMap, VjpEqualsJacobianTransposeProduct) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double radius : {1e-4, 1.0, 3.5, 7.0, 1e-6}) {
    const Vec3 omega = random_direction(rng) * radius;
    const Eigen::Vector4d adjoint(n(rng), n(rng), n(rng), n(rng));
    const Vec3 expected = quat_from_exp_map_jacobian(omega).transpose() * adjoint;
    EXPECT_LT((quat_from_exp_map_vjp(omega, adjoint) - expected).norm(), 1e-12) << radius;
  }
}

TEST(ExpMap, HalfAngleSineVariantsGiveTheSameBits) {
  // Forward kinematics keeps sin(angle / 2) and the VJP reuses it: the bits must not move.
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double radius : {1e-6, 1e-4, 1.0, 3.1, 3.5, 7.0, 2 * kPi + 3e-6, 20.0}) {
    SCOPED_TRACE(radius);
    const Vec3 omega = random_direction(rng) * radius;
    double s = -1.0;
    const Quat q = quat_from_exp_map(omega, &s);
    const Eigen::Vector4d adjoint(n(rng), n(rng), n(rng), n(rng));
    const double norm = omega.norm();
    const double angle = wrap_angle(norm);
    if (std::abs(angle) <= kSmallAngle) {
      EXPECT_EQ(q.coeffs(), Quat::Identity().coeffs());
      EXPECT_EQ(s, 0.0);
      EXPECT_EQ(quat_from_exp_map_vjp(omega, q, s, adjoint), Vec3::Zero());
      continue;
    }
    // Written out as the two functions were before they shared the sine.
    const Vec3 u = omega / norm;
    EXPECT_EQ(q.coeffs(), quat_from_axis_angle(u, angle).coeffs());
    const double s_ref = std::sin(0.5 * angle), c_ref = std::cos(0.5 * angle);
    EXPECT_EQ(s, s_ref);
    const Vec3 g = adjoint.head<3>();
    const Vec3 expected = (s_ref / norm) * (g - u * u.dot(g)) +
                          (0.5 * c_ref * u.dot(g) - 0.5 * s_ref * adjoint[3]) * u;
    EXPECT_EQ(quat_from_exp_map_vjp(omega, q, s, adjoint), expected);
    EXPECT_EQ(quat_from_exp_map_vjp(omega, adjoint), expected);
  }
}

TEST(AxisAngle, FlipsToPositiveW) {
  const Vec3 u = Vec3(0, 0.6, 0.8);
  const Quat q = quat_from_axis_angle(u, 1.0);
  const Quat minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  Vec3 axis;
  double angle;
  axis_angle_from_quat(minus_q, axis, angle);
  EXPECT_NEAR(angle, 1.0, 1e-14);
  EXPECT_LT((axis - u).norm(), 1e-14);
  // A rotation by 4 rad about u is one of 2 pi - 4 about -u.
  axis_angle_from_quat(quat_from_axis_angle(u, 4.0), axis, angle);
  EXPECT_NEAR(angle, 2 * kPi - 4.0, 1e-12);
  EXPECT_LT((axis + u).norm(), 1e-12);
  axis_angle_from_quat(Quat::Identity(), axis, angle);
  EXPECT_EQ(angle, 0.0);
  EXPECT_EQ(axis, Vec3::UnitX());
}

TEST(AngleBetween, IsTheRelativeRotationAngle) {
  std::mt19937 rng(5);
  for (int i = 0; i < 100; ++i) {
    const Quat a = random_quat(rng), b = random_quat(rng);
    const double angle = angle_between(a, b);
    EXPECT_NEAR(angle, a.angularDistance(b), 1e-9);
    EXPECT_NEAR(angle, angle_between(b, a), 1e-12);
    // Sign of either quaternion does not matter.
    EXPECT_NEAR(angle, angle_between(Quat(-a.coeffs()), b), 1e-12);
    EXPECT_GE(angle, 0.0);
    EXPECT_LE(angle, kPi);
  }
  const Quat a = random_quat(rng);
  EXPECT_EQ(angle_between(a, small_rotation(Vec3(1.5e-5, 0, 0)) * a), 0.0);  // |v| < 1e-5
  EXPECT_GT(angle_between(a, small_rotation(Vec3(3e-5, 0, 0)) * a), 0.0);
  EXPECT_EQ(angle_between_grad_b(a, a), Vec3::Zero());
}

TEST(AngleBetween, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(6);
  for (int i = 0; i < 20; ++i) {
    const Quat a = random_quat(rng), b = random_quat(rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
    auto of_b = [&](const Eigen::VectorXd& d) {
      return angle_between(a, small_rotation(Vec3(d[0], d[1], d[2])) * b);
    };
    auto of_a = [&](const Eigen::VectorXd& d) {
      return angle_between(small_rotation(Vec3(d[0], d[1], d[2])) * a, b);
    };
    const Vec3 grad_b = angle_between_grad_b(a, b);
    EXPECT_TRUE(testing::check_gradient(of_b, zero, Eigen::VectorXd(grad_b)));
    EXPECT_TRUE(testing::check_gradient(of_a, zero, Eigen::VectorXd(-grad_b)));
  }
}

TEST(AngleBetween, BothAtOnceGiveTheBitsOfTheTwoCalls) {
  std::mt19937 rng(8);
  for (int i = 0; i < 200; ++i) {
    const Quat a = random_quat(rng);
    // Random pairs, and pairs near the small-angle cut-off on both sides.
    const Quat b = i % 3 == 0   ? random_quat(rng)
                   : i % 3 == 1 ? small_rotation(Vec3(1.9e-5, 0.4e-5 * (i % 7), 0)) * a
                                : small_rotation(Vec3(0, 2.1e-5, 0)) * a;
    Vec3 grad;
    const double angle = angle_between_and_grad_b(a, b, &grad);
    EXPECT_EQ(angle, angle_between(a, b)) << i;
    EXPECT_EQ(grad, angle_between_grad_b(a, b)) << i;
  }
}

TEST(Hinge, AngleRoundTripsAndFollowsTheSignRule) {
  const Vec3 axis = Vec3(1, -2, 2).normalized();
  for (double theta : {-3.0, -1.0, -0.01, 0.3, 2.0, 3.1}) {
    const Quat q = hinge_rotation(axis, theta);
    EXPECT_NEAR(hinge_angle(axis, q), theta, 1e-12);
    // Against the joint axis the same rotation reads as the negated angle.
    EXPECT_NEAR(hinge_angle(-axis, q), -theta, 1e-12);
  }
  // Beyond pi the angle wraps (w >= 0 representation).
  EXPECT_NEAR(hinge_angle(axis, hinge_rotation(axis, 4.0)), 4.0 - 2 * kPi, 1e-12);
  // A rotation about an axis perpendicular to the hinge has no hinge part.
  EXPECT_EQ(hinge_angle(Vec3::UnitZ(), quat_from_axis_angle(Vec3::UnitX(), 0.5)), 0.0);
  // Axis-angle sign rule for an off-axis rotation: the full angle, signed by the dot product.
  const Quat tilted = quat_from_axis_angle(Vec3(0.6, 0.0, -0.8), 1.2);
  EXPECT_NEAR(hinge_angle(Vec3::UnitX(), tilted), 1.2, 1e-12);
  EXPECT_NEAR(hinge_angle(Vec3::UnitZ(), tilted), -1.2, 1e-12);
}

}  // namespace
}  // namespace motionopt
