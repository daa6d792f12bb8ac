#pragma once
// The inertial-leg-odometry estimator of paper §V-A: one call per 1 kHz tick.
//
//   tick(imu, joints, publish):
//     1. predict with the IMU (dt from the timestamps),
//     2. publish(predicted)  -- the state the controller gets, at once (paper §VI),
//     3. leg odometry: kinematics, contact probabilities, weighted base velocity, Kalman update.
//
// Everything is allocated in the constructor; tick() never touches the heap, makes no OS call and
// is deterministic: the same inputs give the same bits.
#include <algorithm>
#include <array>

#include "legato/estimator/contact_classifier.hpp"
#include "legato/estimator/correction.hpp"
#include "legato/estimator/correction_pool.hpp"
#include "legato/estimator/counters.hpp"
#include "legato/estimator/ekf_update.hpp"
#include "legato/estimator/history.hpp"
#include "legato/estimator/imu_process_model.hpp"
#include "legato/estimator/joint_rate.hpp"
#include "legato/estimator/leg_odometry.hpp"
#include "legato/estimator/mount_levelling.hpp"
#include "legato/estimator/params.hpp"
#include "legato/estimator/robot_model.hpp"
#include "legato/estimator/samples.hpp"
#include "legato/estimator/state.hpp"
#include "legato/estimator/static_initializer.hpp"

namespace legato {

enum class EstimatorStatus : std::uint8_t { kInitialising = 0, kRunning = 1 };

/// Status bits of a published estimate.
enum EstimateFlag : std::uint32_t {
  kFlagImuRefused = 1u << 0,        // this tick's IMU sample was refused; the state is the last one
  kFlagImuGap = 1u << 1,            // the sample came late (dt > 1.5 periods) or after a long gap
  kFlagNoLegOdometry = 1u << 2,     // the last update had no leg odometry (IMU only)
  kFlagLegOdometryGated = 1u << 3,  // the last leg-odometry measurement failed its gate
};

/// The base link's state as the controller sees it (converted from the IMU-frame filter).
struct BaseStateEstimate {
  TimeNs time_ns = 0;
  EstimatorStatus status = EstimatorStatus::kInitialising;
  std::uint32_t flags = 0;
  Vec3 position = Vec3::Zero();          // x_w_b
  Quat orientation = Quat::Identity();   // world <- base
  Vec3 velocity = Vec3::Zero();          // base velocity in the base frame
  Vec3 angular_velocity = Vec3::Zero();  // base frame, bias-corrected
  Vec3 position_std = Vec3::Zero();      // 1-sigma, world axes
  Vec3 velocity_std = Vec3::Zero();      // 1-sigma, filter body axes
  Vec3 attitude_std = Vec3::Zero();      // 1-sigma of the rotation-vector error, rad
};

class Estimator {
 public:
  Estimator(const RobotModel& model, const EstimatorParams& params);

  /// One tick. Calls publish(const BaseStateEstimate&) with the predicted state before the
  /// leg-odometry update, then applies the update. Returns the predicted state.
  template <typename Publish>
  const BaseStateEstimate& tick(const ImuSample& imu, const JointSample& joints,
                                Publish&& publish) {
    tick_filter_steps_ = 0;
    predict(imu);
    publish(static_cast<const BaseStateEstimate&>(predicted_));
    if (!(predicted_.flags & kFlagImuRefused)) {
      if (status_ == EstimatorStatus::kRunning) {
        update_leg_odometry(joints);
        record_head();
      } else {
        finish_initialisation_if_ready(joints);
      }
    }
    refilter(params_.corrections.max_refilter_steps_per_tick);
    max_tick_filter_steps_ = std::max(max_tick_filter_steps_, tick_filter_steps_);
    return predicted_;
  }
  const BaseStateEstimate& tick(const ImuSample& imu, const JointSample& joints) {
    return tick(imu, joints, [](const BaseStateEstimate&) {});
  }

  /// Attach a VO or AICP measurement of the past at its capture time. The history from there on
  /// is re-filtered at most max_refilter_steps_per_tick entries per tick; the head adopts the
  /// result when the cursor reaches it. Refusals are counted per reason.
  AttachResult attach_correction(const Correction& correction);

  /// Filter steps (prediction + updates of one history entry) of the last tick, and the most of
  /// any tick: at most 1 + max_refilter_steps_per_tick.
  [[nodiscard]] int last_tick_filter_steps() const { return tick_filter_steps_; }
  /// Leg-odometry refusals in a row after which the update is forced (gating.max_refused_s).
  [[nodiscard]] int max_leg_odometry_refusals() const { return max_lo_refusals_; }
  [[nodiscard]] int max_tick_filter_steps() const { return max_tick_filter_steps_; }
  [[nodiscard]] bool refiltering() const { return refiltering_; }
  [[nodiscard]] const History& history() const { return history_; }
  /// Memory of one history entry in bytes.
  [[nodiscard]] static constexpr std::size_t bytes_per_history_entry() {
    return sizeof(HistoryEntry);
  }

  /// Starts the filter at a given state (tests, replay from a known pose); skips initialisation.
  void start_at(const FilterState& state);

  [[nodiscard]] EstimatorStatus status() const { return status_; }
  /// The filter state after this tick's update (IMU/body frame of eq. 1).
  [[nodiscard]] const FilterState& posterior() const { return filter_; }
  /// The posterior converted to the base link, as published.
  [[nodiscard]] BaseStateEstimate posterior_estimate() const { return to_base(filter_, 0); }
  [[nodiscard]] const BaseStateEstimate& predicted() const { return predicted_; }
  [[nodiscard]] const EstimatorCounters& counters() const { return counters_; }
  [[nodiscard]] const LegOdometryMeasurement& last_leg_odometry() const { return last_lo_; }
  [[nodiscard]] const std::array<FootObservation, kMaxLegs>& feet() const { return feet_; }
  [[nodiscard]] const RobotModel& model() const { return model_; }
  [[nodiscard]] const EstimatorParams& params() const { return params_; }
  /// What the start-up levelling of the IMU mount did (InitParams::level_mount_from_feet).
  [[nodiscard]] const MountLevelling& mount_levelling() const { return mount_levelling_; }

 private:
  void predict(const ImuSample& imu);
  void update_leg_odometry(const JointSample& joints);
  /// The steps shared by the live tick and the re-filtering, so both give the same bits.
  void integrate(FilterState& s, const Vec3& gyro0, const Vec3& accel0, const Vec3& gyro1,
                 const Vec3& accel1, double dt) const;
  UpdateOutcome apply_leg_odometry(FilterState& s, const HistoryEntry& in,
                                   std::int32_t& consecutive, bool count);
  /// Flat soles: the gyro bias that the stance soles' rate measures (docs/architecture.md).
  void apply_sole_rate(FilterState& s, const HistoryEntry& in, bool count);
  void apply_corrections(std::int64_t seq, FilterState& s);
  void record_head();
  /// This tick's flat-sole measurement (last_sole_) from feet_ and the feet leg odometry used;
  /// `gyro_var` the gyro's white-noise variance in one sample.
  void measure_sole_rate(double gyro_var);
  /// Seconds since the last joint sample; nominal_dt_s when that is not a usable step.
  [[nodiscard]] double joint_dt(const JointSample& joints) const;
  /// Flat soles turning faster than sole_max_rate (rolling on heel or toe):
  /// FootObservation::rolling.
  void mark_rolling_soles();
  void replay_entry(std::int64_t seq);
  void refilter(int budget);
  bool state_at(TimeNs t, NominalState& out) const;
  void finish_initialisation_if_ready(const JointSample& joints);
  /// StandingDetection::kFeet: every leg in contact and still against the base (observes feet_).
  bool feet_standing(const JointSample& joints);
  /// `standing`: at the end of the standing window, a leg with no joint rate yet (differentiated
  /// velocities, the first reading) is taken at rest rather than left out.
  void observe_feet(const JointSample& joints, double dt, bool standing = false);
  void level_mount(const Vec3& mean_specific_force);
  /// R_base_imu_ and what derives from it (q_base_imu_, base_origin_in_imu_, the identity flag).
  void set_mounting(const Mat3& R_base_imu);
  [[nodiscard]] BaseStateEstimate to_base(const FilterState& s, std::uint32_t flags) const;

  RobotModel model_;
  EstimatorParams params_;
  Vec3 gravity_world_;
  // Rotation and position of the IMU (= filter body) frame in the base frame.
  Mat3 R_base_imu_ = Mat3::Identity();  // set_mounting()
  Vec3 t_base_imu_;
  Quat q_base_imu_ = Quat::Identity();
  Vec3 base_origin_in_imu_ = Vec3::Zero();  // -R_base_imu^T t_base_imu
  bool imu_axes_are_base_axes_ = true;
  MountLevelling mount_levelling_;

  EstimatorStatus status_ = EstimatorStatus::kInitialising;
  StaticInitializer initializer_;
  bool init_window_complete_ = false;
  // StandingDetection::kFeet: the last tick's verdict, and the distances from the first foot to
  // the others at the start of the window (when have_standing_distances_).
  bool feet_were_standing_ = false;
  bool have_standing_distances_ = false;
  std::array<double, kMaxLegs> standing_distances_{};
  ContactClassifier contact_;
  JointRateDifferentiator joint_rates_;
  LegOdometry leg_odometry_;

  FilterState filter_{};
  BaseStateEstimate predicted_{};
  ImuSample last_imu_{};
  bool have_last_imu_ = false;
  TimeNs last_joint_time_ns_ = 0;
  std::array<FootObservation, kMaxLegs> feet_{};
  std::array<bool, kMaxLegs> impact_active_{};
  LegOdometryMeasurement last_lo_{};
  struct SoleRateMeasurement {
    bool valid = false;
    Vec3 gyro_bias = Vec3::Zero();  // raw gyro less the rate the soles give the base
    Mat3 covariance = Mat3::Identity();
  } last_sole_{};
  std::int32_t consecutive_lo_refusals_ = 0;
  std::int32_t max_lo_refusals_ = 1;             // gating.max_refused_s in ticks of nominal_dt_s
  std::int32_t consecutive_aicp_gated_ = 0;      // AICP poses gated in a row (first evaluations)
  StepKind head_step_kind_ = StepKind::kAnchor;  // how the live filter reached this tick
  Vec3 gyro_bias_reference_ = Vec3::Zero();      // fixed at start: leg odometry's rate offset
  EstimatorCounters counters_{};

  History history_;
  CorrectionPool pool_;
  RecentCorrectionIds recent_ids_;
  bool refiltering_ = false;
  std::int64_t cursor_ = 0;  // next history entry to re-filter
  int tick_filter_steps_ = 0;
  int max_tick_filter_steps_ = 0;
};

}  // namespace legato
