#pragma once
// Ground-truth motion of the base link, like a controlled robot: stand, then follow a plan of
// commanded body velocities (forward, lateral, yaw rate), each change blended smoothly, with the
// height, roll and pitch oscillations of a walking gait (paper Fig. 4). On a world with ramps the
// base keeps its height above the ramp and aligns its attitude with the slope.
//
// Heading and commanded speeds are closed form; the horizontal position is their integral,
// evaluated by Gauss-Legendre quadrature on a 10 ms knot grid (exact to rounding for these smooth
// functions). Velocities and accelerations: central differences of that closed form.
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::sim {

class World;

/// A commanded body velocity held for `duration_s` (the blend into it starts at its start).
struct MotionSegment {
  double duration_s = 1.0;
  double forward = 0.0;   // m/s along the base's heading
  double lateral = 0.0;   // m/s to the left
  double yaw_rate = 0.0;  // rad/s
};

struct BaseMotionSpec {
  Vec3 start_position = Vec3(0.0, 0.0, 0.65);  // base link in the world at t = 0 (z: on flat floor)
  double start_yaw = 0.0;
  double stand_duration_s = 3.0;  // standing still, gait off, before the plan starts
  double ramp_duration_s = 2.0;   // blend time of every change of command
  /// The plan after standing. Empty: one segment of the three speeds below, forever.
  std::vector<MotionSegment> segments;
  double forward_speed = 0.0;      // m/s
  double lateral_speed = 0.0;      // m/s
  double yaw_rate = 0.0;           // rad/s (turning in place when the speeds are zero)
  double height_amplitude = 0.01;  // m, oscillation at twice the gait frequency when moving
  double roll_amplitude = 0.01;    // rad, at the gait frequency
  double pitch_amplitude = 0.005;  // rad, at twice the gait frequency
  double sway_amplitude = 0.0;     // m, lateral sway at the gait frequency (crawl)
  double gait_frequency_hz = 1.6;  // stride frequency
  /// Terrain the base follows (ramps); null: flat floor at z = 0. Not owned.
  const World* world = nullptr;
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
  explicit BaseMotion(const BaseMotionSpec& spec);
  [[nodiscard]] BasePose pose(double t) const;
  [[nodiscard]] BaseKinematics kinematics(double t) const;
  /// 0 while standing, rising smoothly to 1 at the end of the first blend (gait active).
  [[nodiscard]] double activity(double t) const;
  /// Commanded body velocity (forward, lateral, yaw rate) at t, blended.
  [[nodiscard]] Vec3 command(double t) const;
  /// Heading (yaw of the plan, without oscillations) at t.
  [[nodiscard]] double heading(double t) const;
  /// End of the last finite segment (infinity when the plan never ends).
  [[nodiscard]] double plan_end_s() const { return plan_end_s_; }
  [[nodiscard]] const BaseMotionSpec& spec() const { return spec_; }

 private:
  struct Change {
    double t = 0.0;
    Vec3 delta = Vec3::Zero();  // change of (forward, lateral, yaw rate)
  };
  [[nodiscard]] Vec3 horizontal_velocity(double t) const;  // world (x, y, 0)
  [[nodiscard]] Vec3 horizontal_position(double t) const;  // integral from 0, world (x, y, 0)
  void extend_knots(double t) const;

  BaseMotionSpec spec_;
  /// Index of the first change still blending at t (all before it are complete).
  [[nodiscard]] std::size_t first_blending(double t) const;

  std::vector<Change> changes_;
  // Prefix sums over complete changes: the command, and sum of delta_yaw_rate * (t_j + blend/2)
  // (a complete change j adds delta_yaw_rate * (t - t_j - blend/2) to the heading).
  std::vector<Vec3> prefix_command_;
  std::vector<double> prefix_yaw_offset_;
  double plan_end_s_ = 0.0;
  mutable std::vector<Vec3> knots_;  // horizontal position at k * kKnot
};

}  // namespace legato::sim
