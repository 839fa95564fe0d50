#include "kinematics/rotation.h"

#include <cmath>

namespace motionopt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Quaternion flipped to the hemisphere w >= 0 (same rotation).
Quat positive_hemisphere(const Quat& q) {
  return q.w() < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace

double wrap_angle(double angle) {
  // Inside [-pi, pi] the value is kept bit for bit; PARC's atan2(sin, cos) agrees up to
  // rounding there.
  if (angle >= -kPi && angle <= kPi) return angle;
  return std::atan2(std::sin(angle), std::cos(angle));
}

namespace {

// Also gives the sine of half the angle, which the exp map's VJP reuses.
Quat quat_from_axis_angle(const Vec3& unit_axis, double angle, double* half_angle_sin) {
  const double half = 0.5 * angle;
  const double s = std::sin(half);
  *half_angle_sin = s;
  return Quat(std::cos(half), unit_axis.x() * s, unit_axis.y() * s, unit_axis.z() * s);
}

}  // namespace

Quat quat_from_axis_angle(const Vec3& unit_axis, double angle) {
  double half_angle_sin;
  return quat_from_axis_angle(unit_axis, angle, &half_angle_sin);
}

Quat quat_from_exp_map(const Vec3& omega) {
  double half_angle_sin;
  return quat_from_exp_map(omega, &half_angle_sin);
}

Quat quat_from_exp_map(const Vec3& omega, double* half_angle_sin) {
  const double norm = omega.norm();
  const double angle = wrap_angle(norm);
  *half_angle_sin = 0.0;
  if (std::abs(angle) <= kSmallAngle) return Quat::Identity();
  return quat_from_axis_angle(omega / norm, angle, half_angle_sin);
}

Eigen::Matrix<double, 4, 3> quat_from_exp_map_jacobian(const Vec3& omega) {
  Eigen::Matrix<double, 4, 3> jacobian = Eigen::Matrix<double, 4, 3>::Zero();
  const double norm = omega.norm();
  const double angle = wrap_angle(norm);
  if (std::abs(angle) <= kSmallAngle) return jacobian;
  // q = (u sin(a/2), cos(a/2)), u = omega/|omega|, da/d|omega| = 1 (the wrap shifts by 2 pi k).
  const Vec3 u = omega / norm;
  const double s = std::sin(0.5 * angle);
  const double c = std::cos(0.5 * angle);
  const Mat3 uut = u * u.transpose();
  jacobian.topRows<3>() = (s / norm) * (Mat3::Identity() - uut) + (0.5 * c) * uut;
  jacobian.row(3) = (-0.5 * s) * u.transpose();
  return jacobian;
}

Vec3 quat_from_exp_map_vjp(const Vec3& omega, const Eigen::Vector4d& quat_adjoint) {
  double s;
  const Quat q = quat_from_exp_map(omega, &s);
  return quat_from_exp_map_vjp(omega, q, s, quat_adjoint);
}

Vec3 quat_from_exp_map_vjp(const Vec3& omega, const Quat& q, double half_angle_sin,
                           const Eigen::Vector4d& quat_adjoint) {
  const double norm = omega.norm();
  const double angle = wrap_angle(norm);
  if (std::abs(angle) <= kSmallAngle) return Vec3::Zero();
  const Vec3 u = omega / norm;
  const double s = half_angle_sin;
  const double c = q.w();
  const Vec3 g = quat_adjoint.head<3>();
  const double u_dot_g = u.dot(g);
  // Same as quat_from_exp_map_jacobian(omega).transpose() * quat_adjoint.
  return (s / norm) * (g - u * u_dot_g) + (0.5 * c * u_dot_g - 0.5 * s * quat_adjoint[3]) * u;
}

void axis_angle_from_quat(const Quat& q, Vec3& unit_axis, double& angle) {
  const Quat p = positive_hemisphere(q);
  const double v_norm = p.vec().norm();
  // PARC's cut-off on sin(angle / 2) = |v| of the unit quaternion.
  if (v_norm <= kSmallAngle * p.norm()) {
    unit_axis = Vec3::UnitX();
    angle = 0.0;
    return;
  }
  unit_axis = p.vec() / v_norm;
  angle = 2.0 * std::atan2(v_norm, p.w());
}

Vec3 exp_map_from_quat(const Quat& q) {
  Vec3 axis;
  double angle;
  axis_angle_from_quat(q, axis, angle);
  return axis * angle;
}

double angle_between(const Quat& a, const Quat& b) {
  const Quat d = positive_hemisphere(b * a.conjugate());
  const double v_norm = d.vec().norm();
  if (v_norm <= kSmallAngle) return 0.0;
  return 2.0 * std::atan2(v_norm, d.w());
}

Vec3 angle_between_grad_b(const Quat& a, const Quat& b) {
  // For d = exp([delta]x) * (b conj(a)) the angle changes by axis(d) . delta.
  const Quat d = positive_hemisphere(b * a.conjugate());
  const double v_norm = d.vec().norm();
  if (v_norm <= kSmallAngle) return Vec3::Zero();
  return d.vec() / v_norm;
}

double angle_between_and_grad_b(const Quat& a, const Quat& b, Vec3* grad_b) {
  const Quat d = positive_hemisphere(b * a.conjugate());
  const double v_norm = d.vec().norm();
  if (v_norm <= kSmallAngle) {
    grad_b->setZero();
    return 0.0;
  }
  *grad_b = d.vec() / v_norm;
  return 2.0 * std::atan2(v_norm, d.w());
}

Quat hinge_rotation(const Vec3& unit_axis, double theta) {
  return quat_from_axis_angle(unit_axis, theta);
}

double hinge_angle(const Vec3& unit_axis, const Quat& q) {
  Vec3 axis;
  double angle;
  axis_angle_from_quat(q, axis, angle);
  const double dot = axis.dot(unit_axis);
  // torch.sign semantics: a rotation axis perpendicular to the hinge gives 0.
  if (dot > 0.0) return angle;
  if (dot < 0.0) return -angle;
  return 0.0;
}

}  // namespace motionopt
