#pragma once
// Every tunable of the estimator, with the default a HyQ-class robot starts from.
// docs/tuning.md explains each one; config/hyq.yaml sets them.

namespace legato {

/// IMU noise as continuous-time densities (the numbers on a data sheet or an Allan fit).
struct ImuNoiseParams {
  double gyro_noise_density = 8.7e-5;    // rad/s/sqrt(Hz)   (angle random walk)
  double accel_noise_density = 9.8e-4;   // m/s^2/sqrt(Hz)   (velocity random walk)
  double gyro_bias_random_walk = 1e-6;   // rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 1e-5;  // m/s^3/sqrt(Hz)
  /// Not an IMU figure: a random walk on position (m/sqrt(s)) for the slow errors of the
  /// proprioceptive position that the white leg-odometry noise does not describe (feet settling,
  /// compliance, slips: centimetres over seconds). It lets delayed VO and AICP corrections move
  /// the estimate by what they measure; it changes nothing without them (position is not
  /// observed by leg odometry). 0: a perfect model.
  double position_random_walk = 0.0;
  /// Not IMU figures either: random walks (m/s/sqrt(s)) of leg odometry's velocity bias b_lo in
  /// the world frame, across and along gravity. The feet settling into the ground and the legs'
  /// compliance make leg odometry's vertical velocity wrong by mm/s for seconds; VO and AICP
  /// corrections estimate it through this state. 0: b_lo stays 0 (the filter of paper eq. 1).
  double lo_bias_random_walk_horizontal = 0.0;
  double lo_bias_random_walk_vertical = 0.0;
  /// The random walks run only while a VO or AICP correction has been applied within this many
  /// seconds: without corrections nothing observes b_lo, and an uncertainty that grows there
  /// would take leg odometry's velocity away from the filter (the height would follow the IMU).
  double lo_bias_window_s = 10.0;
};

/// Plausibility limits of one IMU sample: beyond them the frame is corrupt and is refused.
struct ImuLimits {
  double max_angular_rate = 35.0;     // rad/s (2000 deg/s, the range of common MEMS gyros)
  double max_specific_force = 200.0;  // m/s^2 (about 20 g)
};

enum class BiasMode {
  kHold,      // biases are fixed after initialisation (paper §V: estimated while standing)
  kEstimate,  // biases are random walks estimated online by the EKF
};

/// What says that the robot stands for the start-up window.
enum class StandingDetection {
  kImu,   // the IMU is still: gyro and accelerometer spreads below max_gyro_std, max_accel_std
  kFeet,  // a robot that balances (its base sways, so the IMU is never still): every leg in
          // contact and the distances between the feet unchanged to max_feet_motion_m, the whole
          // window; the gyro's spread still below max_gyro_std, the accelerometer's not tested
};

struct InitParams {
  double stationary_duration_s = 2.0;  // standing window for gravity and gyro bias
  double max_gyro_std = 0.02;          // rad/s: above this the window is not stationary
  double max_accel_std = 0.3;          // m/s^2
  StandingDetection standing = StandingDetection::kImu;
  double max_feet_motion_m = 0.02;  // m: kFeet only
  // Initial 1-sigma uncertainties.
  double sigma_position = 1e-3;    // m
  double sigma_velocity = 0.05;    // m/s
  double sigma_roll_pitch = 0.01;  // rad
  double sigma_yaw = 1e-3;         // rad (yaw is defined by the start, so small)
  double sigma_accel_bias = 0.02;  // m/s^2
  double sigma_gyro_bias = 1e-3;   // rad/s
  // The IMU mount's roll and pitch levelled from the stance feet at the end of the window
  // (mount_levelling.hpp): the robot must start on level ground. Off: the configured mounting.
  bool level_mount_from_feet = false;
  double max_mount_correction = 0.05235987755982989;  // rad (3 deg): a larger tilt is refused
  double min_feet_spread_m = 0.1;                     // the stance feet must span a plane this wide
};

enum class ContactModel {
  kLogistic,        // p = sigma(beta0 + beta1 * f_z)           (Camurri et al., RA-L 2017)
  kSchmittTrigger,  // p in {0, 1} with hysteresis between two force thresholds
};

/// Where a foot's contact force comes from.
enum class ContactForceSource {
  kJointTorques,  // f = -J^-T (tau - tau_g): no contact sensor (Camurri et al., RA-L 2017)
  kFootSensor,    // LegJointSample::foot_normal_force: a foot force/torque sensor's normal force
  kContactFlag,   // LegJointSample::foot_contact_flag: a contact switch, probability 0 or 1
};

struct ContactParams {
  ContactForceSource force_source = ContactForceSource::kJointTorques;
  ContactModel model = ContactModel::kLogistic;
  double beta0 = -6.0;                 // logistic offset
  double beta1 = 0.06;                 // 1/N: p = 0.5 at f_z = -beta0/beta1 = 100 N
  double schmitt_low_n = 60.0;         // N: contact lost below
  double schmitt_high_n = 140.0;       // N: contact made above
  double impact_force_rate = 40000.0;  // N/s: |d f_z / dt| above this marks an impact
  double impact_hold_s = 0.03;         // an impact keeps its flag this long
};

/// Where leg odometry's joint velocities come from.
enum class JointVelocitySource {
  kDrives,          // LegJointSample::velocity, as the drives report it
  kDifferentiated,  // the positions differentiated, low-passed (joint_rate.hpp)
};

struct LegOdometryParams {
  double sigma0 = 0.02;                // m/s: nominal 1-sigma of the base velocity measurement
  double alpha = 0.9;                  // smoothing of the adaptive sigma (per tick)
  double beta = 0.5;                   // share of sigma0 in the target sigma
  double impact_sigma = 0.1;           // m/s added while a stance foot has an impact
  double spread_gain = 1.0;            // multiplies the weighted spread of the feet's velocities
  double joint_velocity_noise = 0.01;  // rad/s: 1-sigma of each joint velocity
  JointVelocitySource joint_velocity_source = JointVelocitySource::kDrives;
  double joint_velocity_filter_s = 0.0;  // s: low-pass time constant of differentiated rates
  double min_contact_probability = 0.2;  // feet below this do not vote
  int min_stance_legs = 1;
  double max_speed = 3.0;  // m/s: larger combined velocities are refused
  double slip_gate = 0.2;  // m/s: a foot this far from the consensus is dropped
  /// Flat soles (robot.legs[].foot.contact: flat; docs/architecture.md, "Flat feet"). A loaded
  /// sole turning faster than sole_max_rate against the world (gyro + A qdot, A: the leg's joint
  /// axes) rolls on its heel or toe: its frame moves, and it does not vote in leg odometry. A
  /// flat one does not turn, so with bias_mode estimate the base's rate -A qdot measures the
  /// gyro's bias; sole_rate_sigma is the 1-sigma of the rate a flat sole still has (a compliant
  /// sole or ankle, a soft floor).
  double sole_rate_sigma = 0.05;  // rad/s
  double sole_max_rate = 0.5;     // rad/s
};

struct GatingParams {
  /// Chi-squared thresholds (Mahalanobis distance squared) per measurement dimension.
  /// 99.9 % quantiles: 1 dof 10.83, 3 dof 16.27, 4 dof 18.47, 6 dof 22.46.
  double chi2_1dof = 10.83;
  double chi2_3dof = 16.27;
  double chi2_4dof = 18.47;
  double chi2_6dof = 22.46;
  /// Leg odometry is gated too, but a velocity residual that stays high means the prior is wrong
  /// (e.g. after a fall): refused for this long in a row, the update is forced. In seconds, so
  /// that the same setting means the same on an IMU at 100 Hz as at 1 kHz (the count of ticks is
  /// max_refused_s / nominal_dt_s; 50 at HyQ's 1 kHz).
  double max_refused_s = 0.05;
};

enum class AicpFusion {
  kPositionOrientation,  // AICP gives position and full orientation (6 dof)
  kPositionYaw,          // position and yaw only (4 dof); roll and pitch stay with the IMU
};

/// Delayed VO / AICP corrections and the bounded re-filtering of the history (paper Fig. 6).
struct CorrectionParams {
  int max_refilter_steps_per_tick = 8;  // B: history entries re-filtered per tick (> 1)
  double future_tolerance_s = 0.05;     // a capture time later than the head by more is refused
  /// Corrections held in the history at once: each stays attached (to be re-applied by later
  /// re-filterings) until its entry leaves the ring. VO at 10 Hz + AICP over 10 s: ~105.
  int max_in_flight = 256;
  AicpFusion aicp_fusion = AicpFusion::kPositionOrientation;
  /// AICP poses gated this many times in a row: the next one is applied without the gate.
  int max_consecutive_aicp_gated = 1;
};

struct EstimatorParams {
  double gravity = 9.80665;  // m/s^2, magnitude; world z points up
  ImuNoiseParams imu{};
  ImuLimits imu_limits{};
  BiasMode bias_mode = BiasMode::kHold;
  InitParams init{};
  ContactParams contact{};
  LegOdometryParams leg_odometry{};
  GatingParams gating{};
  /// IMU sample periods outside (0, max_dt_s] are refused (a clock jump or a duplicate);
  /// a late or missing sample below it is integrated with its true dt.
  double nominal_dt_s = 0.001;
  double max_dt_s = 0.05;
  /// History kept for delayed corrections (sized at start-up; used by re-filtering).
  double history_span_s = 10.0;
  CorrectionParams corrections{};
};

}  // namespace legato
