#pragma once
// IMU error models (Table I sensors): white noise, turn-on bias, bias random walk, scale factor,
// quantisation of the output. The trunk's vibration at touchdowns is the robot's, not the
// sensor's: see ImpactVibration in robot_simulator.hpp.
#include <string_view>

namespace legato::sim {

struct ImuProfile {
  double gyro_noise_density = 0.0;      // rad/s/sqrt(Hz)
  double gyro_bias_random_walk = 0.0;   // rad/s^2/sqrt(Hz)
  double gyro_turn_on_bias = 0.0;       // rad/s, 1-sigma per axis
  double accel_noise_density = 0.0;     // m/s^2/sqrt(Hz)
  double accel_bias_random_walk = 0.0;  // m/s^3/sqrt(Hz)
  double accel_turn_on_bias = 0.0;      // m/s^2, 1-sigma per axis
  double gyro_scale_sigma = 0.0;        // relative scale-factor error, 1-sigma per axis
  double accel_scale_sigma = 0.0;
  double gyro_quantum = 0.0;   // rad/s, output resolution (0: none)
  double accel_quantum = 0.0;  // m/s^2
};

/// The random-walk densities below are chosen so that the bias wanders by its data-sheet bias
/// instability (1-sigma) over 1000 s: rw = instability / sqrt(1000 s).
/// Microstrain 3DM-GX4-25: gyro 8.7e-5 rad/s/sqrt(Hz), bias instability 3.9e-5 rad/s;
/// accel 9.8e-4 m/s^2/sqrt(Hz), 3.9e-4 m/s^2. Scale factor 0.05 % (data-sheet stability),
/// outputs at 16-bit resolution of +-300 deg/s and +-8 g.
ImuProfile mems_profile();
/// KVH 1775 (FOG): gyro 3.5e-6 rad/s/sqrt(Hz), 2.4e-7 rad/s; accel 1.2e-3 m/s^2/sqrt(Hz), 4.9e-4.
/// Scale factor 50 ppm (gyro) and 300 ppm (accel), 32-bit outputs (quantisation negligible:
/// 1e-7 rad/s, 1e-5 m/s^2).
ImuProfile fog_profile();
/// No noise at all (for tests of the models).
ImuProfile ideal_profile();
/// "mems", "fog" or "ideal"; returns false for an unknown name.
bool imu_profile_by_name(std::string_view name, ImuProfile& out);

}  // namespace legato::sim
