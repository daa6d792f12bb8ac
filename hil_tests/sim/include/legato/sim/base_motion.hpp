#pragma once
// Ground-truth motion of the base link: stand, then ramp smoothly to a commanded velocity (forward,
// lateral, yaw rate) and keep it, with the height and attitude oscillations of a trotting robot
// (paper Fig. 4). Closed form in time; derivatives by central differences of that closed form.
#include "legato/estimator/types.hpp"

namespace legato::sim {

struct BaseMotionSpec {
  Vec3 start_position = Vec3(0.0, 0.0, 0.65);  // base link in the world at t = 0
  double start_yaw = 0.0;
  double stand_duration_s = 3.0;   // standing still before the ramp
  double ramp_duration_s = 2.0;    // smooth ramp to the commanded velocity
  double forward_speed = 0.0;      // m/s along the start heading (no turning while walking)
  double lateral_speed = 0.0;      // m/s
  double yaw_rate = 0.0;           // rad/s (turning in place when the speeds are zero)
  double height_amplitude = 0.01;  // m, oscillation at twice the gait frequency when moving
  double roll_amplitude = 0.01;    // rad, at the gait frequency
  double pitch_amplitude = 0.005;  // rad, at twice the gait frequency
  double gait_frequency_hz = 1.6;  // stride frequency of the trot
};

struct BasePose {
  Vec3 position = Vec3::Zero();      // p_w_b
  Mat3 rotation = Mat3::Identity();  // R_w_b
};

struct BaseKinematics {
  BasePose pose;
  Vec3 velocity_world = Vec3::Zero();      // d p_w_b / dt
  Vec3 acceleration_world = Vec3::Zero();  // d^2 p_w_b / dt^2
  Vec3 angular_velocity_world = Vec3::Zero();
  Vec3 angular_acceleration_world = Vec3::Zero();
};

class BaseMotion {
 public:
  explicit BaseMotion(const BaseMotionSpec& spec) : spec_(spec) {}
  [[nodiscard]] BasePose pose(double t) const;
  [[nodiscard]] BaseKinematics kinematics(double t) const;
  /// 0 while standing, rising smoothly to 1 at the end of the ramp.
  [[nodiscard]] double activity(double t) const;
  [[nodiscard]] const BaseMotionSpec& spec() const { return spec_; }

 private:
  BaseMotionSpec spec_;
};

}  // namespace legato::sim
