#pragma once
// Basic fixed-size types of the estimator. Everything here is sized at compile time so that the
// tick never touches the heap (DESIGN.md, "Conventions").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace legato {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Time: int64 nanoseconds of CLOCK_MONOTONIC on the control computer.
using TimeNs = std::int64_t;
inline constexpr double kNsToS = 1e-9;

/// Compile-time maxima of the kinematic description; the runtime counts come from config.
inline constexpr int kMaxLegs = 6;
inline constexpr int kMaxJointsPerLeg = 6;

using LegJointVec = Eigen::Matrix<double, kMaxJointsPerLeg, 1>;
using LegJacobian = Eigen::Matrix<double, 3, kMaxJointsPerLeg>;

/// Skew-symmetric matrix [v]x such that [v]x * w = v.cross(w).
inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// Exponential map of SO(3) as a quaternion (exact, with a small-angle series).
inline Quat quat_exp(const Vec3& theta) {
  const double angle = theta.norm();
  if (angle < 1e-8) {
    Quat q(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
    return q.normalized();
  }
  const double half = 0.5 * angle;
  const Vec3 axis = theta / angle;
  const double s = std::sin(half);
  return {std::cos(half), s * axis.x(), s * axis.y(), s * axis.z()};
}

/// Logarithm of a unit quaternion as a rotation vector (shortest rotation).
inline Vec3 quat_log(const Quat& q_in) {
  Quat q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 u = q.vec();
  const double s = u.norm();
  if (s < 1e-12) return 2.0 * u;
  return 2.0 * std::atan2(s, q.w()) * (u / s);
}

/// Rotation matrix from roll, pitch, yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Mat3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

}  // namespace legato
