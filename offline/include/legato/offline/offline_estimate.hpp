#pragma once
// A recorded log through the estimator (legato-estimate): the same Estimator as the 1 kHz
// binary, ticked by the log's IMU samples as the firmware is, with the config's re-filtering
// budget B per tick, the dataset's delayed corrections attached when they arrive, and the
// online (published) estimate handed out at every tick. With a ground truth the published
// estimate is kept at eval_rate_hz beside the truth for the paper's metrics.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/counters.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/eval/trajectory_errors.hpp"
#include "legato/offline/dataset.hpp"

namespace legato::offline {

struct EstimateOptions {
  AssemblyOptions assembly;
  /// TUM or CSV ground truth; empty: none.
  std::string truth_file;
  /// Rate of the poses kept for the metrics (the first published state of each 1 / rate bin).
  double eval_rate_hz = 100.0;
  /// Re-filtering steps per tick; 0: the config's corrections.max_refilter_steps_per_tick (B).
  int refilter_budget = 0;
  /// Every published state (the online estimate), e.g. for a TUM file. May be empty.
  std::function<void(const BaseStateEstimate&)> on_published;
  /// Progress in [0, 1] of the IMU file, about every 1 %. May be empty.
  std::function<void(double)> on_progress;
  /// Every refused row's message as it happens. May be empty.
  std::function<void(const std::string&)> on_refusal;
};

/// What the corrections of the dataset became.
struct CorrectionStats {
  long read = 0;
  long vo = 0, aicp = 0;  // of those read, by source
  long attached = 0;
  long refused = 0;  // any AttachResult but kAttached (the estimator's counters say why)
  long pending = 0;  // arrived after the last IMU sample
};

/// A trajectory's metrics against the truth (the estimator's, or the baseline's).
struct TrajectoryMetrics {
  std::vector<eval::PosePoint> estimate, truth;  // the estimate in the truth's world
  double distance_m = 0.0;
  eval::DdtResult ddt;
  eval::AbsoluteTrajectoryError ate, ate_yaw;
  eval::RelativePoseError rpe;  // over 1 s
  double end_point_drift_cm_per_m = 0.0;
  /// Aligns `estimate` to the truth's world (express_in_truth_world) and computes the metrics.
  void evaluate();
};

struct EstimateResult {
  DatasetInfo info;
  RefusalLog refusals;
  StreamStats imu, joints, contacts, truth;
  CorrectionStats corrections;
  long samples_without_joints = 0;
  double max_joint_age_s = 0.0;
  double imu_period_median_s = 0.0;   // measured over the first 1000 steps
  double nominal_dt_s = 0.0;          // the estimator's IMU period
  bool nominal_dt_from_data = false;  // the config gives none: the data's median period
  EstimatorCounters counters;
  MountLevelling mount_levelling;
  TimeNs first_ns = 0, last_ns = 0;
  TimeNs running_since_ns = 0;  // 0: the estimator never ran
  long ticks_running = 0;
  int num_legs = 0;
  std::array<std::string, kMaxLegs> leg_names;
  /// Share of the running ticks each foot was in contact (probability >= 0.5), and touchdowns.
  std::array<double, kMaxLegs> stance_share{};
  std::array<long, kMaxLegs> touchdowns{};
  double data_duration_s = 0.0;       // last - first IMU sample
  double wall_s = 0.0;                // reading and estimation
  std::vector<std::string> warnings;  // settings that do not fit the data

  // With a truth: the published estimate (in the truth's world: express_in_truth_world) and the
  // truth at the same times, and the metrics.
  bool has_truth = false;
  TrajectoryMetrics metrics;
  /// The naive foot-anchored odometry (naive_odometry.hpp) at the same times, when the dataset
  /// has the IMU's own attitude (orientation.csv) and foot forces (contacts.csv).
  bool has_baseline = false;
  TrajectoryMetrics baseline;
  RefusalLog baseline_refusals;  // of its own readers (orientation.csv, contacts.csv)

  [[nodiscard]] double realtime_factor() const {
    return wall_s > 0.0 ? data_duration_s / wall_s : 0.0;
  }
};

/// Runs the dataset in `dataset_dir` through an Estimator made from `robot`. Throws DatasetError
/// when the dataset cannot be used at all; refused rows are counted in the result.
EstimateResult run_estimate(const config::RobotConfig& robot, const std::string& dataset_dir,
                            const EstimateOptions& options);

}  // namespace legato::offline
