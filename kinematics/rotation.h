// Rotations as PARC uses them (SPEC-losses.md, "Conventions").
// Quaternions are Eigen::Quaterniond, whose coeffs() are stored (x, y, z, w): PARC's order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motionopt {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

// Below this rotation angle an exp map is the identity and angle(a, b) is 0 (PARC's cut-off).
inline constexpr double kSmallAngle = 1e-5;

// Exp map -> quaternion: angle |omega| wrapped to [-pi, pi], axis omega/|omega|;
// identity when |wrapped angle| <= kSmallAngle.
Quat quat_from_exp_map(const Vec3& omega);
// The same, also giving sin of half the wrapped angle (0 in the identity region), which the
// VJP below takes instead of recomputing it.
Quat quat_from_exp_map(const Vec3& omega, double* half_angle_sin);
// d(x, y, z, w)/d(omega), 4 by 3, of exactly quat_from_exp_map (zero in the identity region);
// the reference the VJP below is tested against.
Eigen::Matrix<double, 4, 3> quat_from_exp_map_jacobian(const Vec3& omega);
// Vector-Jacobian product of quat_from_exp_map: quat_adjoint^T * d(x, y, z, w)/d(omega),
// without forming the 4 by 3 matrix (quat_adjoint in (x, y, z, w) order).
Vec3 quat_from_exp_map_vjp(const Vec3& omega, const Eigen::Vector4d& quat_adjoint);
// The same bits, given q = quat_from_exp_map(omega, &half_angle_sin): its w is the cosine.
Vec3 quat_from_exp_map_vjp(const Vec3& omega, const Quat& q, double half_angle_sin,
                           const Eigen::Vector4d& quat_adjoint);
// Quaternion -> exp map: axis * angle after flipping to w >= 0 (so |result| <= pi); zero
// when |v| <= kSmallAngle * |q| (PARC's cut-off on sin(angle / 2)). q need not be unit.
Vec3 exp_map_from_quat(const Quat& q);

Quat quat_from_axis_angle(const Vec3& unit_axis, double angle);
// Axis-angle of q after flipping to w >= 0; angle in [0, pi]. Axis is (1, 0, 0) and angle 0
// for the identity and below the same cut-off as exp_map_from_quat.
void axis_angle_from_quat(const Quat& q, Vec3& unit_axis, double& angle);

// Rotation angle of b * conj(a), in [0, pi]; 0 when |v| <= kSmallAngle (PARC).
double angle_between(const Quat& a, const Quat& b);
// Gradient of angle_between(a, b) under a world-frame (left) perturbation of b:
// b' = exp([delta]x) * b  =>  d angle = grad . delta. The gradient for a is its negative.
// Zero where angle_between returns 0.
Vec3 angle_between_grad_b(const Quat& a, const Quat& b);
// Both at once (one product b * conj(a)): the same bits as the two calls.
double angle_between_and_grad_b(const Quat& a, const Quat& b, Vec3* grad_b);

// Hinge joint: rotation about the joint axis; back (SPEC): the axis-angle angle of q, negated
// where its axis points against the joint axis (0 when perpendicular, as torch.sign). Any
// off-axis part of q is not projected out: PARC reads the full angle.
Quat hinge_rotation(const Vec3& unit_axis, double theta);
double hinge_angle(const Vec3& unit_axis, const Quat& q);

// Wraps an angle to [-pi, pi].
double wrap_angle(double angle);

}  // namespace motionopt
