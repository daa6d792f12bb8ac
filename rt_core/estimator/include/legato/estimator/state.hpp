#pragma once
// The base state of paper eq. 1, with leg odometry's velocity bias, and its 18-dimensional error
// state.
//   X = [ x_w_b, xdot_b_b, theta_w_b, b_a, b_w, b_lo ]
// Position in the world, velocity in the base frame, orientation as a unit quaternion (world <-
// base) whose uncertainty is a rotation vector in the base frame (R = R_hat * Exp(dtheta)), and the
// accelerometer and gyro biases, and b_lo, the slow error of leg odometry's velocity in the world
// frame (feet settling into the ground, leg compliance: mostly vertical), a random walk that only
// the delayed VO and AICP corrections observe (docs/tuning.md, imu_noise.lo_bias_*); it starts
// at 0 with no uncertainty. Here "base" is the filter's body frame, which coincides with the
// IMU frame; the estimator converts to the robot's base link at its outputs.
#include <limits>

#include "legato/estimator/types.hpp"

namespace legato {

inline constexpr int kStateDim = 18;
/// Offsets of the 3-blocks of the error state.
enum ErrorBlock : int { kPos = 0, kVel = 3, kAtt = 6, kAccBias = 9, kGyroBias = 12, kLoBias = 15 };

using ErrorVec = Eigen::Matrix<double, kStateDim, 1>;
using Covariance = Eigen::Matrix<double, kStateDim, kStateDim>;

struct NominalState {
  Vec3 position = Vec3::Zero();         // x_w_b
  Vec3 velocity = Vec3::Zero();         // xdot_b_b
  Quat orientation = Quat::Identity();  // theta_w_b
  Vec3 accel_bias = Vec3::Zero();       // b_a
  Vec3 gyro_bias = Vec3::Zero();        // b_w
  Vec3 lo_bias = Vec3::Zero();          // b_lo (world frame, m/s)
};

/// A state with its covariance at a time: what the filter holds and what it publishes.
struct FilterState {
  TimeNs time_ns = 0;
  NominalState x{};
  Covariance P = Covariance::Zero();
  /// Bias-corrected angular rate of the body at time_ns (not a state, but part of the output).
  Vec3 angular_velocity = Vec3::Zero();
  /// Time of the newest entry at which a VO or AICP correction was applied (kNoCorrection: none
  /// yet): b_lo's random walk runs only while corrections observe it (ImuNoiseParams).
  TimeNs last_correction_ns = kNoCorrection;
  static constexpr TimeNs kNoCorrection = std::numeric_limits<TimeNs>::min();
};

}  // namespace legato
