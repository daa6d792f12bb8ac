#include "legato/sim/base_motion.hpp"

#include <cmath>

namespace legato::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Smooth step r(s) = s^3 (10 - 15 s + 6 s^2) on [0, 1] and its integral.
double smoothstep(double s) {
  return s <= 0 ? 0 : s >= 1 ? 1 : s * s * s * (10 - 15 * s + 6 * s * s);
}
double smoothstep_integral(double s) {
  if (s <= 0) return 0.0;
  if (s >= 1) return 0.5 + (s - 1.0);  // integral over [0, 1] is 1/2
  return s * s * s * s * (2.5 - 3.0 * s + s * s);
}

}  // namespace

double BaseMotion::activity(double t) const {
  return smoothstep((t - spec_.stand_duration_s) / spec_.ramp_duration_s);
}

BasePose BaseMotion::pose(double t) const {
  const double s = (t - spec_.stand_duration_s) / spec_.ramp_duration_s;
  // Distance-like integral of the ramp: seconds of full-speed motion since the start.
  const double moved_s = spec_.ramp_duration_s * smoothstep_integral(s);
  const double a = smoothstep(s);
  const double yaw = spec_.start_yaw + spec_.yaw_rate * moved_s;
  const double w = 2.0 * kPi * spec_.gait_frequency_hz;
  const double phase = w * std::max(0.0, t - spec_.stand_duration_s);

  BasePose p;
  const Vec3 heading(std::cos(spec_.start_yaw), std::sin(spec_.start_yaw), 0.0);
  const Vec3 left(-heading.y(), heading.x(), 0.0);
  p.position = spec_.start_position + heading * (spec_.forward_speed * moved_s) +
               left * (spec_.lateral_speed * moved_s);
  p.position.z() += a * spec_.height_amplitude * std::sin(2.0 * phase);
  const double roll = a * spec_.roll_amplitude * std::sin(phase);
  const double pitch = a * spec_.pitch_amplitude * std::sin(2.0 * phase + 0.5);
  p.rotation = rpy_to_matrix(roll, pitch, yaw);
  return p;
}

BaseKinematics BaseMotion::kinematics(double t) const {
  constexpr double h = 1e-4;
  BaseKinematics k;
  k.pose = pose(t);
  const BasePose pm = pose(t - h), pp = pose(t + h);
  k.velocity_world = (pp.position - pm.position) / (2 * h);
  k.acceleration_world = (pp.position - 2.0 * k.pose.position + pm.position) / (h * h);
  // World-frame angular velocity: R(t+h) R(t-h)^T = Exp(w_w 2h).
  auto omega_at = [&](double tc) {
    const Mat3 Ra = pose(tc - h).rotation, Rb = pose(tc + h).rotation;
    return Vec3(quat_log(Quat(Rb * Ra.transpose())) / (2 * h));
  };
  k.angular_velocity_world = omega_at(t);
  k.angular_acceleration_world = (omega_at(t + h) - omega_at(t - h)) / (2 * h);
  return k;
}

}  // namespace legato::sim
