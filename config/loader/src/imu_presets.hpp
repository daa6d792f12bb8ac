#pragma once
// IMU noise presets for common units (estimator.imu_noise.preset), from their data sheets or
// from a measured Allan-deviation fit. Private to legato_robot_config; docs/tuning.md lists them.
#include <string>
#include <string_view>

#include "legato/estimator/params.hpp"

namespace legato::config::detail {

struct ImuPreset {
  const char* name;
  const char* unit;               // maker and model
  const char* source;             // where the figures come from
  double gyro_noise_density;      // rad/s/sqrt(Hz)
  double gyro_bias_instability;   // rad/s, the Allan floor
  double accel_noise_density;     // m/s^2/sqrt(Hz)
  double accel_bias_instability;  // m/s^2
  double max_angular_rate;        // rad/s, the measurement range
  double max_specific_force;      // m/s^2
};

/// The preset called `name`, or nullptr.
const ImuPreset* find_imu_preset(std::string_view name);
/// The names of every preset, comma-separated (for error messages).
std::string imu_preset_names();
/// Sets the noise densities, the bias random walks (the floor over sqrt(1000 s), docs/tuning.md
/// step 2) and the limits (the ranges) of `preset`.
void apply_imu_preset(const ImuPreset& preset, ImuNoiseParams& noise, ImuLimits& limits);

}  // namespace legato::config::detail
