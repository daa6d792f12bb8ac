#include "legato/estimator/static_initializer.hpp"

#include <cmath>

namespace legato {

Quat attitude_from_gravity(const Vec3& f) {
  // At rest f_b = R^T (0, 0, g): roll and pitch from its direction, yaw = 0.
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  return Quat(rpy_to_matrix(roll, pitch, 0.0)).normalized();
}

void StaticInitializer::restart() {
  count_ = 0;
  sum_w_.setZero();
  sum_w2_.setZero();
  sum_f_.setZero();
  sum_f2_.setZero();
}

bool StaticInitializer::add(const ImuSample& s) {
  if (count_ == 0) start_ns_ = s.time_ns;
  ++count_;
  sum_w_ += s.angular_rate;
  sum_w2_ += s.angular_rate.cwiseAbs2();
  sum_f_ += s.specific_force;
  sum_f2_ += s.specific_force.cwiseAbs2();
  const double elapsed = static_cast<double>(s.time_ns - start_ns_) * kNsToS;
  if (elapsed < params_.stationary_duration_s || count_ < 2) return false;

  const double n = static_cast<double>(count_);
  const Vec3 mean_w = sum_w_ / n;
  const Vec3 mean_f = sum_f_ / n;
  const Vec3 var_w = (sum_w2_ / n - mean_w.cwiseAbs2()).cwiseMax(0.0);
  const Vec3 var_f = (sum_f2_ / n - mean_f.cwiseAbs2()).cwiseMax(0.0);
  // A robot that balances sways: its accelerometer's spread says nothing of standing, its feet
  // do (the estimator restarts the window when they move, StandingDetection::kFeet).
  const bool test_accel = params_.standing == StandingDetection::kImu;
  if (std::sqrt(var_w.maxCoeff()) > params_.max_gyro_std ||
      (test_accel && std::sqrt(var_f.maxCoeff()) > params_.max_accel_std)) {
    ++restarts_;
    restart();
    return false;
  }
  result_.orientation = attitude_from_gravity(mean_f);
  result_.gyro_bias = mean_w;
  result_.mean_specific_force = mean_f;
  return true;
}

}  // namespace legato
