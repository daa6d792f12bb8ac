#include "imu_presets.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace legato::config::detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDegPerHour = kDeg / 3600.0;
constexpr double kMicroG = 9.80665e-6;
constexpr double kG = 9.80665;

constexpr std::array<ImuPreset, 7> kPresets = {{
    {"xsens_mti_600", "Xsens MTi-600 series (MTi-630/670/680), MEMS",
     "data sheet: gyro 0.007 deg/s/sqrt(Hz), 8 deg/h; accelerometer 60 ug/sqrt(Hz), 10 ug; "
     "2000 deg/s, 10 g",
     0.007 * kDeg, 8.0 * kDegPerHour, 60.0 * kMicroG, 10.0 * kMicroG, 2000.0 * kDeg, 10.0 * kG},
    {"xsens_mti_100", "Xsens MTi-100 series, MEMS",
     "Allan fit of a 2 h static log (imu_utils; ../shared/data/imu_allan, xsens): gyro 1.56e-4 "
     "rad/s/sqrt(Hz), floor 5.84e-5 rad/s; accelerometer 7.85e-4, floor 3.21e-4; data-sheet "
     "ranges 450 deg/s, 20 g",
     1.5642e-4, 5.8371e-5, 7.8532e-4, 3.2065e-4, 450.0 * kDeg, 20.0 * kG},
    {"bosch_bmi088", "Bosch BMI088, MEMS",
     "data sheet: gyro 0.014 deg/s/sqrt(Hz), 2 deg/h; accelerometer 175 ug/sqrt(Hz); "
     "2000 deg/s, 24 g (accelerometer floor taken as 40 ug)",
     0.014 * kDeg, 2.0 * kDegPerHour, 175.0 * kMicroG, 40.0 * kMicroG, 2000.0 * kDeg, 24.0 * kG},
    {"microstrain_3dm_gx5", "MicroStrain 3DM-GX5-25/45, MEMS",
     "data sheet: gyro 0.005 deg/s/sqrt(Hz), 8 deg/h; accelerometer 25 ug/sqrt(Hz), 0.04 mg; "
     "300 deg/s, 8 g (the standard ranges)",
     0.005 * kDeg, 8.0 * kDegPerHour, 25.0 * kMicroG, 40.0 * kMicroG, 300.0 * kDeg, 8.0 * kG},
    {"microstrain_3dm_gx4", "MicroStrain 3DM-GX4, MEMS",
     "Allan fit of a 2 h static log (imu_utils; ../shared/data/imu_allan, gx4): gyro 6.58e-5, "
     "floor 4.50e-5 rad/s; accelerometer 9.08e-4, floor 4.41e-4; data-sheet ranges 300 deg/s, 5 g",
     6.5816e-5, 4.5024e-5, 9.0800e-4, 4.4091e-4, 300.0 * kDeg, 5.0 * kG},
    {"adis16448", "Analog Devices ADIS16448 (the EuRoC VI-Sensor), MEMS",
     "Allan fit (imu_utils; ../shared/data/imu_allan, 16448): gyro 1.86e-4, floor 7.25e-5 rad/s; "
     "accelerometer 1.99e-3, floor 1.21e-3; data-sheet ranges 1000 deg/s, 18 g",
     1.8582e-4, 7.2452e-5, 1.9862e-3, 1.2148e-3, 1000.0 * kDeg, 18.0 * kG},
    {"kvh_1775", "KVH 1775, fibre-optic gyro (HyQ's IMU in the paper)",
     "data sheet: angle random walk 0.012 deg/sqrt(h), 0.05 deg/h; accelerometer 0.12 mg/sqrt(Hz), "
     "0.05 mg; 490 deg/s, 10 g",
     0.012 / 60.0 * kDeg, 0.05 * kDegPerHour, 120.0 * kMicroG, 50.0 * kMicroG, 490.0 * kDeg,
     10.0 * kG},
}};

}  // namespace

const ImuPreset* find_imu_preset(std::string_view name) {
  for (const ImuPreset& p : kPresets)
    if (name == p.name) return &p;
  return nullptr;
}

std::string imu_preset_names() {
  std::string names;
  for (const ImuPreset& p : kPresets) {
    if (!names.empty()) names += ", ";
    names += p.name;
  }
  return names;
}

void apply_imu_preset(const ImuPreset& preset, ImuNoiseParams& noise, ImuLimits& limits) {
  const double window = std::sqrt(1000.0);
  noise.gyro_noise_density = preset.gyro_noise_density;
  noise.accel_noise_density = preset.accel_noise_density;
  noise.gyro_bias_random_walk = preset.gyro_bias_instability / window;
  noise.accel_bias_random_walk = preset.accel_bias_instability / window;
  limits.max_angular_rate = preset.max_angular_rate;
  limits.max_specific_force = preset.max_specific_force;
}

}  // namespace legato::config::detail
