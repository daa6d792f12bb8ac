#pragma once
// The simulated robot of the foundation issue: a kinematic HyQ-like robot that stands, then trots
// (or turns in place) with ideal or slipping feet, and the IMU and joint sensors that observe it.
// Deterministic from its seed.
#include <array>
#include <random>

#include "legato/estimator/robot_model.hpp"
#include "legato/estimator/samples.hpp"
#include "legato/sim/base_motion.hpp"
#include "legato/sim/imu_profile.hpp"
#include "legato/sim/leg_errors.hpp"
#include "legato/sim/trot_gait.hpp"

namespace legato::sim {

struct JointSensorNoise {
  double position_sigma = 0.0;       // rad
  double velocity_sigma = 0.0;       // rad/s
  double torque_sigma = 0.0;         // N m
  double position_resolution = 0.0;  // rad, encoder step (0: continuous)
};

/// HyQ's joint sensors: 16-bit absolute encoders (9.6e-5 rad steps) with 0.1 mrad noise, joint
/// rates with 5 mrad/s, torques (load cells) with 0.5 N m.
JointSensorNoise hyq_joint_sensors();

/// A stance foot of `leg` slides with `velocity_world` during [start_s, end_s].
struct SlipSpec {
  int leg = -1;  // -1: no slip
  double start_s = 0.0;
  double end_s = 0.0;
  Vec3 velocity_world = Vec3::Zero();
};

/// Structural vibration of the trunk after each touchdown, seen by the IMU and not by the legs:
/// the second derivative of a displacement bump s^3 e^(-s/tau) sin(w s), scaled to a peak of
/// accel_amplitude (and the first derivative of an angle bump for the gyro), so that it
/// integrates to zero velocity and zero displacement: vibration, not motion. Hydraulic HyQ
/// trotting: a few m/s^2 at 60 Hz.
struct ImpactVibration {
  double accel_amplitude = 3.0;  // m/s^2 per touchdown, mostly vertical
  double gyro_amplitude = 0.05;  // rad/s per touchdown, about the trunk's x and y
  double frequency_hz = 60.0;
  double decay_s = 0.015;
  /// The touchdown's force transient on the foot (half sine), seen by the joint torques: the
  /// foot's momentum stopped by the ground. Motion is prescribed, so it moves nothing.
  double impact_force_n = 250.0;
  double impact_duration_s = 0.012;
  static ImpactVibration none() { return {0.0, 0.0, 60.0, 0.015, 0.0, 0.012}; }
};

struct SimulatorSpec {
  double rate_hz = 1000.0;
  /// Spherical feet roll on the ground in stance (no slip at the contact point): the foot centre
  /// moves by r times the foot's rotation, ~8 mm per HyQ trot step. Physics, not an error: on by
  /// default; off gives a point foot whose centre stays put.
  bool rolling_feet = true;
  /// Errors of real legs (calibration, compliance, slips, soft ground); on by default.
  LegErrors errors{};
  double gravity = 9.80665;
  BaseMotionSpec motion{};
  GaitSpec gait{};
  ImuProfile imu{};
  JointSensorNoise joints{};
  SlipSpec slip{};
  ImpactVibration vibration{};
  /// Deterministic bias offsets added to the random turn-on biases, and a gyro bias step.
  Vec3 accel_bias_offset = Vec3::Zero();
  Vec3 gyro_bias_offset = Vec3::Zero();
  Vec3 gyro_bias_step = Vec3::Zero();
  double gyro_bias_step_time_s = 1e300;
  std::uint64_t seed = 1;
  TimeNs start_time_ns = 1'000'000'000;  // the first sample's time
};

struct GroundTruth {
  TimeNs time_ns = 0;
  Vec3 position = Vec3::Zero();         // p_w_b of the base link
  Quat orientation = Quat::Identity();  // world <- base
  Vec3 velocity_base = Vec3::Zero();    // base-link velocity in the base frame
  Vec3 angular_velocity_base = Vec3::Zero();
  Vec3 imu_position = Vec3::Zero();  // IMU origin in the world
  Vec3 imu_velocity = Vec3::Zero();  // IMU origin velocity in the IMU frame
  Quat imu_orientation = Quat::Identity();
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 accel_bias = Vec3::Zero();
  std::array<bool, kMaxLegs> stance{};
};

struct SimSample {
  ImuSample imu;
  JointSample joints;
  GroundTruth truth;
};

class RobotSimulator {
 public:
  RobotSimulator(const RobotModel& model, const std::array<LegJointVec, kMaxLegs>& nominal_q,
                 const SimulatorSpec& spec);

  /// The sample at tick index k (k = 0, 1, ...): call with increasing k.
  const SimSample& step();
  [[nodiscard]] const SimulatorSpec& spec() const { return spec_; }
  [[nodiscard]] const BaseMotion& motion() const { return motion_; }
  [[nodiscard]] double time_s() const { return static_cast<double>(tick_) / spec_.rate_hz; }
  /// The trunk's vibration rate in the last sample (IMU frame): what blurs the camera at impacts.
  [[nodiscard]] const Vec3& vibration_rate() const { return vibration_gyro_; }

 private:
  RobotModel model_;  // the true robot: the config's, with the link-length errors
  SimulatorSpec spec_;
  BaseMotion motion_;
  TrotGait gait_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<LegJointVec, kMaxLegs> q_{};  // IK state (previous solution)
  // Rolling of each foot: offset of its centre since touchdown (world), carried into the swing
  // and blended out there; the centre's velocity of the last tick.
  std::array<Vec3, kMaxLegs> roll_offset_{};
  std::array<Vec3, kMaxLegs> liftoff_offset_{};
  std::array<Vec3, kMaxLegs> roll_velocity_{};
  std::array<bool, kMaxLegs> was_stance_{};
  std::array<Vec3, kMaxLegs> stance_extra_{};  // slip + sink offset of the current stance
  std::array<double, kMaxLegs> deflection_{};  // compliance deflection of the last tick
  std::array<LegJointVec, kMaxLegs> encoder_offset_{};
  std::array<LegJointVec, kMaxLegs> previous_qd_{};
  std::array<double, kMaxLegs> touchdown_time_{};  // last touchdown of each leg (s), -inf: none
  Vec3 gyro_scale_ = Vec3::Zero(), accel_scale_ = Vec3::Zero();  // relative errors
  Vec3 bump_peaks_ = Vec3::Ones();      // peaks of the vibration's accel and rate shapes
  Vec3 vibration_gyro_ = Vec3::Zero();  // vibration rate of the last sample (IMU frame)
  Vec3 gyro_bias_ = Vec3::Zero(), accel_bias_ = Vec3::Zero();
  long tick_ = 0;
  SimSample out_{};

  Vec3 gaussian3(double sigma);
  /// Vibration of the trunk (IMU frame) from the recent touchdowns: accel, gyro, tilt angle.
  void impact_vibration(double t, Vec3& accel, Vec3& gyro, Vec3& angle) const;
  static TrotGait make_gait(const RobotModel& model,
                            const std::array<LegJointVec, kMaxLegs>& nominal_q,
                            const BaseMotion& motion, const GaitSpec& gait);
};

}  // namespace legato::sim
