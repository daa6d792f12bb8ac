#pragma once
// What the estimator refused or noticed, counted per reason; read by telemetry.
#include <cstdint>

namespace legato {

struct EstimatorCounters {
  std::uint64_t ticks = 0;
  // IMU input
  std::uint64_t imu_refused_non_finite = 0;
  std::uint64_t imu_refused_not_monotonic = 0;  // dt <= 0 (duplicate or reordered sample)
  std::uint64_t imu_gap_too_long = 0;           // dt > max_dt: not integrated, re-anchored
  std::uint64_t imu_late = 0;                   // dt > 1.5 nominal periods, integrated with true dt
  // Initialisation
  std::uint64_t init_restarts = 0;  // a window that was not stationary
  // Joint input and leg odometry
  std::uint64_t legs_refused_non_finite = 0;
  std::uint64_t legs_stale = 0;  // marked invalid by the sample assembly
  std::uint64_t lo_updates = 0;
  std::uint64_t lo_gated = 0;   // chi-squared gate
  std::uint64_t lo_forced = 0;  // applied after max_consecutive_refusals
  std::uint64_t lo_too_few_stance_legs = 0;
  std::uint64_t lo_too_fast = 0;
  std::uint64_t lo_not_positive_definite = 0;
  std::uint64_t feet_slip_rejected = 0;
  std::uint64_t impacts = 0;  // rising edges of a foot's impact flag
  // Exteroceptive corrections (delayed VO / AICP; implemented with the history).
  std::uint64_t corrections_refused_unsupported = 0;
};

}  // namespace legato
