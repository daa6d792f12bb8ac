#include "legato/eval/drift.hpp"

#include <cmath>
#include <stdexcept>

namespace legato::eval {

DriftSummary drift_summary(const std::vector<TrajectoryPoint>& est,
                           const std::vector<TrajectoryPoint>& truth) {
  if (est.size() != truth.size() || est.size() < 2) {
    throw std::invalid_argument("drift_summary: trajectories must have the same length >= 2");
  }
  DriftSummary d;
  for (std::size_t i = 1; i < truth.size(); ++i)
    d.distance_m += (truth[i].position - truth[i - 1].position).norm();
  d.duration_s = static_cast<double>(truth.back().time_ns - truth.front().time_ns) * kNsToS;
  d.end_error = (est.back().position - est.front().position) -
                (truth.back().position - truth.front().position);
  if (d.distance_m > 0.0) {
    d.drift_cm_per_m = 100.0 * d.end_error.norm() / d.distance_m;
    d.drift_axis_cm_per_m = 100.0 * d.end_error.cwiseAbs() / d.distance_m;
  }
  const double yaw_err = std::remainder(
      (est.back().yaw - est.front().yaw) - (truth.back().yaw - truth.front().yaw), 2.0 * M_PI);
  if (d.duration_s > 0.0) d.yaw_drift_deg_per_s = std::abs(yaw_err) * 180.0 / M_PI / d.duration_s;
  return d;
}

}  // namespace legato::eval
