#pragma once
// Records a scenario to disk in legato's dataset format (docs/dataset.md): every stream with its
// timestamps and the ground truth, so that other tools (and the perception side) can replay it.
//
//   DIR/dataset.yaml           what was recorded: scenario, seed, IMU, rates, sensor models
//   DIR/imu.csv                time_ns, gyro xyz (rad/s), accel xyz (m/s^2), IMU frame, 1 kHz
//   DIR/joints.csv             time_ns, then per leg and joint: q (rad), qd (rad/s), tau (N m),
//                              raw drive convention (sign/offset as in the robot config)
//   DIR/ground_truth.csv       time_ns, base position, orientation (qw qx qy qz), base-frame
//                              velocity and angular velocity, stance flag per leg, 1 kHz
//   DIR/ground_truth.tum       the same poses in TUM format (s, x y z, qx qy qz qw), 100 Hz
//   DIR/camera/frames.csv      capture_ns, arrival_ns, ambient, blur_px, grey and depth files
//   DIR/camera/grey/NNNNNN.pgm 8-bit binary PGM (P5), left camera
//   DIR/camera/depth/NNNNNN.pgm 16-bit binary PGM (P5, big-endian), depth in mm, 0 = none
//   DIR/lidar/scans.csv        per scan: index, start_ns, beam_period_ns, spindle angle at beam 0
//                              (rad), spindle rate (rad/s), beams
//   DIR/lidar/ranges.f32       little-endian float32 ranges (m, 0 = no return), scan after scan
#include <array>
#include <string>

#include "legato/estimator/robot_model.hpp"
#include "legato/sim/leg_errors.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/stereo_camera.hpp"

namespace legato::sim {

struct DatasetOptions {
  double duration_s = 0.0;  // <= 0: the scenario's length
  std::uint64_t seed = 1;
  std::string imu = "fog";  // mems | fog | ideal
  LegErrors errors{};
  bool vibration = true;  // touchdown impacts (ImpactVibration); false: none
  bool camera = true;
  int camera_width = 1024, camera_height = 1024;
  double camera_rate_hz = 10.0;
  bool lidar = true;
};

struct DatasetSummary {
  long imu_samples = 0;
  long camera_frames = 0;
  long lidar_scans = 0;
  double wall_s = 0.0;
  double render_s = 0.0;  // of which camera rendering
  double lidar_s = 0.0;   // of which LIDAR ray casting
};

/// Writes the dataset into `dir` (created; existing files are overwritten). Throws
/// std::runtime_error when a file cannot be written or the IMU name is unknown.
DatasetSummary record_dataset(const RobotModel& model,
                              const std::array<LegJointVec, kMaxLegs>& nominal_q,
                              const Scenario& scenario, const DatasetOptions& options,
                              const std::string& dir);

}  // namespace legato::sim
