#pragma once
// The base state of paper eq. 1 and its 15-dimensional error state.
//   X = [ x_w_b, xdot_b_b, theta_w_b, b_a, b_w ]
// Position in the world, velocity in the base frame, orientation as a unit quaternion (world <-
// base) whose uncertainty is a rotation vector in the base frame (R = R_hat * Exp(dtheta)), and the
// accelerometer and gyro biases. Here "base" is the filter's body frame, which coincides with the
// IMU frame; the estimator converts to the robot's base link at its outputs.
#include "legato/estimator/types.hpp"

namespace legato {

inline constexpr int kStateDim = 15;
/// Offsets of the 3-blocks of the error state.
enum ErrorBlock : int { kPos = 0, kVel = 3, kAtt = 6, kAccBias = 9, kGyroBias = 12 };

using ErrorVec = Eigen::Matrix<double, kStateDim, 1>;
using Covariance = Eigen::Matrix<double, kStateDim, kStateDim>;

struct NominalState {
  Vec3 position = Vec3::Zero();         // x_w_b
  Vec3 velocity = Vec3::Zero();         // xdot_b_b
  Quat orientation = Quat::Identity();  // theta_w_b
  Vec3 accel_bias = Vec3::Zero();       // b_a
  Vec3 gyro_bias = Vec3::Zero();        // b_w
};

/// A state with its covariance at a time: what the filter holds and what it publishes.
struct FilterState {
  TimeNs time_ns = 0;
  NominalState x{};
  Covariance P = Covariance::Zero();
  /// Bias-corrected angular rate of the body at time_ns (not a state, but part of the output).
  Vec3 angular_velocity = Vec3::Zero();
};

}  // namespace legato
