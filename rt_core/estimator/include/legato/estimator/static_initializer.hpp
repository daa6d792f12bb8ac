#pragma once
// Initialisation while standing (paper §V: biases are estimated while the robot is stationary):
// over a window of stationary_duration_s, the mean specific force gives the gravity direction
// (roll and pitch; yaw is defined as zero) and the mean angular rate gives the gyro bias.
// A window whose spread shows motion is discarded and started again.
#include "legato/estimator/params.hpp"
#include "legato/estimator/samples.hpp"

namespace legato {

struct StaticInitResult {
  Quat orientation = Quat::Identity();  // world <- body, yaw = 0
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 mean_specific_force = Vec3::Zero();
};

class StaticInitializer {
 public:
  explicit StaticInitializer(const InitParams& params) : params_(params) {}

  /// Adds one sample; returns true once a stationary window is complete (result() then holds).
  bool add(const ImuSample& s);
  [[nodiscard]] const StaticInitResult& result() const { return result_; }
  [[nodiscard]] int restarts() const { return restarts_; }
  void restart();

 private:
  InitParams params_;
  StaticInitResult result_{};
  TimeNs start_ns_ = 0;
  long count_ = 0;
  Vec3 sum_w_ = Vec3::Zero(), sum_w2_ = Vec3::Zero();
  Vec3 sum_f_ = Vec3::Zero(), sum_f2_ = Vec3::Zero();
  int restarts_ = 0;
};

/// Attitude with zero yaw whose body z axis is along the measured specific force at rest.
Quat attitude_from_gravity(const Vec3& mean_specific_force);

}  // namespace legato
