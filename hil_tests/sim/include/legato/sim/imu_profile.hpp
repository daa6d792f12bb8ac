#pragma once
// IMU error models: white noise, turn-on bias and bias random walk (Table I sensors).
#include <string_view>

namespace legato::sim {

struct ImuProfile {
  double gyro_noise_density = 0.0;      // rad/s/sqrt(Hz)
  double gyro_bias_random_walk = 0.0;   // rad/s^2/sqrt(Hz)
  double gyro_turn_on_bias = 0.0;       // rad/s, 1-sigma per axis
  double accel_noise_density = 0.0;     // m/s^2/sqrt(Hz)
  double accel_bias_random_walk = 0.0;  // m/s^3/sqrt(Hz)
  double accel_turn_on_bias = 0.0;      // m/s^2, 1-sigma per axis
};

/// The random-walk densities below are chosen so that the bias wanders by its data-sheet bias
/// instability (1-sigma) over 1000 s: rw = instability / sqrt(1000 s).
/// Microstrain 3DM-GX4-25: gyro 8.7e-5 rad/s/sqrt(Hz), bias instability 3.9e-5 rad/s;
/// accel 9.8e-4 m/s^2/sqrt(Hz), 3.9e-4 m/s^2.
ImuProfile mems_profile();
/// KVH 1775 (FOG): gyro 3.5e-6 rad/s/sqrt(Hz), 2.4e-7 rad/s; accel 1.2e-3 m/s^2/sqrt(Hz), 4.9e-4.
ImuProfile fog_profile();
/// No noise at all (for tests of the models).
ImuProfile ideal_profile();
/// "mems", "fog" or "ideal"; returns false for an unknown name.
bool imu_profile_by_name(std::string_view name, ImuProfile& out);

}  // namespace legato::sim
