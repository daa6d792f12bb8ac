#pragma once
// Drift of an estimated trajectory against ground truth, per distance travelled.
// (The full evaluation of the paper -- DDT of eq. 10 over windows, eq. 11, ATE/RPE -- comes with
// the simulator issue; this is the end-point drift the built-in scenario reports.)
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::eval {

struct TrajectoryPoint {
  TimeNs time_ns = 0;
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;  // rad
};

struct DriftSummary {
  double duration_s = 0.0;
  double distance_m = 0.0;                  // travelled by the ground truth
  Vec3 end_error = Vec3::Zero();            // (est_end - est_0) - (true_end - true_0), m
  double drift_cm_per_m = 0.0;              // |end_error| / distance, in cm per m
  Vec3 drift_axis_cm_per_m = Vec3::Zero();  // |component| / distance
  double yaw_drift_deg_per_s = 0.0;         // |yaw error at the end| / duration
};

/// Both trajectories sampled at the same times (same length, at least two points).
DriftSummary drift_summary(const std::vector<TrajectoryPoint>& estimate,
                           const std::vector<TrajectoryPoint>& truth);

}  // namespace legato::eval
