#include "legato/sim/imu_profile.hpp"

#include <cmath>

namespace legato::sim {
namespace {
const double kRwWindow = std::sqrt(1000.0);
}

ImuProfile mems_profile() {
  ImuProfile p;
  p.gyro_noise_density = 8.7e-5;
  p.gyro_bias_random_walk = 3.9e-5 / kRwWindow;
  p.gyro_turn_on_bias = 3.9e-5;
  p.accel_noise_density = 9.8e-4;
  p.accel_bias_random_walk = 3.9e-4 / kRwWindow;
  p.accel_turn_on_bias = 3.9e-4;
  p.gyro_scale_sigma = 5e-4;
  p.accel_scale_sigma = 5e-4;
  p.gyro_quantum = 600.0 * 3.14159265358979323846 / 180.0 / 65536.0;  // 1.6e-4 rad/s
  p.accel_quantum = 16.0 * 9.80665 / 65536.0;                         // 2.4e-3 m/s^2
  return p;
}

ImuProfile fog_profile() {
  ImuProfile p;
  p.gyro_noise_density = 3.5e-6;
  p.gyro_bias_random_walk = 2.4e-7 / kRwWindow;
  p.gyro_turn_on_bias = 2.4e-7;
  p.accel_noise_density = 1.2e-3;
  p.accel_bias_random_walk = 4.9e-4 / kRwWindow;
  p.accel_turn_on_bias = 4.9e-4;
  p.gyro_scale_sigma = 5e-5;
  p.accel_scale_sigma = 3e-4;
  p.gyro_quantum = 1e-7;
  p.accel_quantum = 1e-5;
  return p;
}

ImuProfile ideal_profile() { return ImuProfile{}; }

bool imu_profile_by_name(std::string_view name, ImuProfile& out) {
  if (name == "mems") {
    out = mems_profile();
    return true;
  }
  if (name == "fog") {
    out = fog_profile();
    return true;
  }
  if (name == "ideal") {
    out = ideal_profile();
    return true;
  }
  return false;
}

}  // namespace legato::sim
