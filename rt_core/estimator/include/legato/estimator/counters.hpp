#pragma once
// What the estimator refused or noticed, counted per reason; read by telemetry.
#include <cstdint>

namespace legato {

struct EstimatorCounters {
  std::uint64_t ticks = 0;
  // IMU input
  std::uint64_t imu_refused_non_finite = 0;
  std::uint64_t imu_refused_out_of_range = 0;   // beyond imu_limits (a corrupt frame)
  std::uint64_t imu_refused_not_monotonic = 0;  // dt <= 0 (duplicate or reordered sample)
  std::uint64_t imu_gap_too_long = 0;           // dt > max_dt: not integrated, re-anchored
  std::uint64_t imu_late = 0;                   // dt > 1.5 nominal periods, integrated with true dt
  // Initialisation
  std::uint64_t init_restarts = 0;  // a window that was not stationary
  // Joint input and leg odometry
  std::uint64_t legs_refused_non_finite = 0;
  std::uint64_t legs_stale = 0;  // marked invalid by the sample assembly
  std::uint64_t lo_updates = 0;
  std::uint64_t lo_gated = 0;      // chi-squared gate
  std::uint64_t lo_forced = 0;     // applied after max_consecutive_refusals
  std::uint64_t sole_updates = 0;  // flat soles' rate fused (gyro bias, docs/architecture.md)
  std::uint64_t sole_gated = 0;    // refused by the chi-squared gate
  std::uint64_t sole_rolling = 0;  // stance soles left out: turning faster than sole_max_rate
  std::uint64_t lo_too_few_stance_legs = 0;
  std::uint64_t lo_too_fast = 0;
  std::uint64_t lo_not_positive_definite = 0;
  std::uint64_t feet_slip_rejected = 0;
  std::uint64_t impacts = 0;  // rising edges of a foot's impact flag
  // Exteroceptive corrections (delayed VO / AICP) and re-filtering.
  std::uint64_t corrections_attached = 0;
  std::uint64_t corrections_refused_not_running = 0;
  std::uint64_t corrections_refused_invalid = 0;
  std::uint64_t corrections_refused_duplicate = 0;
  std::uint64_t corrections_refused_too_old = 0;
  std::uint64_t corrections_refused_in_future = 0;
  std::uint64_t corrections_refused_pool_full = 0;
  std::uint64_t corrections_applied = 0;  // on their first evaluation
  std::uint64_t corrections_gated = 0;    // Mahalanobis gate, on their first evaluation
  std::uint64_t corrections_forced = 0;   // AICP applied ungated after max_consecutive_aicp_gated
  std::uint64_t refilter_restarts = 0;    // a correction landed behind the running cursor
  std::uint64_t refilter_overruns = 0;    // the ring overwrote entries the cursor still needed
};

}  // namespace legato
