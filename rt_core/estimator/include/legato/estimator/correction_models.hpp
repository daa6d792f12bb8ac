#pragma once
// Measurement models of the delayed corrections, applied to the filter state of the history entry
// at (or just after) their capture time.
//   VO (paper eq. 5-6): the relative motion of the base from t_start to t_end, chained onto the
//     history's posterior at t_start, gives a world position of the base at t_end (translation
//     only, as in the paper).
//   AICP (§V-C): the base pose in the world at t_end, fused as position + orientation or as
//     position + yaw.
// Both measurements are moved from their capture time to the entry's time with the state's
// velocity and angular rate (at most one tick, 1 ms).
#include "legato/estimator/correction.hpp"
#include "legato/estimator/ekf_update.hpp"
#include "legato/estimator/params.hpp"

namespace legato {

/// The IMU (filter body) frame in the robot's base frame.
struct ImuMounting {
  Mat3 R_base_imu = Mat3::Identity();
  Vec3 t_base_imu = Vec3::Zero();
};

/// `at_start` is the posterior at c.t_start_ns (interpolated between history entries).
UpdateReport apply_visual_odometry(FilterState& s, const Correction& c,
                                   const NominalState& at_start, const ImuMounting& m,
                                   const EstimatorParams& p);

/// `ungated`: applied whatever its Mahalanobis distance (a forced re-localisation).
UpdateReport apply_aicp(FilterState& s, const Correction& c, const ImuMounting& m,
                        const EstimatorParams& p, bool ungated = false);

/// Linear interpolation of position, velocity and biases and slerp of the attitude between two
/// nominal states at fraction a in [0, 1].
NominalState interpolate(const NominalState& x0, const NominalState& x1, double a);

}  // namespace legato
