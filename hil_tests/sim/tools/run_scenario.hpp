#pragma once
// Scenarios through the estimator, offline: the simulator's 1 kHz IMU and joint samples go
// through the same rt_core Estimator the RT binary runs (unlimited re-filtering budget), and what
// is kept is the online estimate, the state published to the controller at each tick (paper
// Fig. 6, right), beside the ground truth. With VO, the simulated stereo head is rendered and run
// through legato's VO (perception_link/vo) with the online estimate at each capture as its prior
// (the state stream); each window reaches the estimator at capture + 125 ms + 42 ms (Table I:
// the stereo's latency and the VO's integration latency), never at its capture time. With AICP,
// the spinning LIDAR's line scans are accumulated with the online estimate and aligned by AICP
// (tools/run_aicp.hpp); an aligned sweep reaches the estimator at its end + 10 ms + 600 ms (Table
// I: the LIDAR's latency and AICP's integration latency).
#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/estimator/counters.hpp"
#include "legato/estimator/mount_levelling.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/eval/trajectory_errors.hpp"
#include "legato/sim/leg_errors.hpp"
#include "legato/sim/scenarios.hpp"
#include "run_aicp.hpp"

namespace legato::tools {

struct RunOptions {
  double duration_s = 0.0;  // <= 0: the scenario's full length
  std::uint64_t seed = 1;
  sim::LegErrors errors{};
  bool vibration = true;
  double rate_hz = 1000.0;  // IMU and joint sample rate (the paper's 1 kHz)
  // The stereo head of the VO runs.
  int camera_width = 512;
  int camera_height = 512;
  double camera_rate_hz = 10.0;
  double vo_latency_s = 0.125 + 0.042;    // capture to the estimator (Table I)
  double aicp_latency_s = 0.010 + 0.600;  // end of a sweep to the estimator (Table I)
};

/// One run: an IMU ("mems" or "fog") and a sensor configuration ("imu-lo", "imu-lo-vo",
/// "imu-lo-aicp" or "imu-lo-vo-aicp").
struct RunSpec {
  std::string imu;
  std::string config = "imu-lo";
};

/// One VO window as it was sent to the estimator (vo_windows.csv, docs/visual_odometry.md): the
/// motion it measured with its covariance, beside the true motion over the same interval.
struct VoWindowRecord {
  std::int64_t start_ns = 0, end_ns = 0;
  Vec3 translation = Vec3::Zero();  // measured, in the base frame at the start
  Quat rotation = Quat::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();  // [t, rot]
  int inliers = 0;
  Vec3 true_translation = Vec3::Zero();  // from the ground truth, when the run ends
  Mat3 true_rotation = Mat3::Identity();
};

struct VoRunStatistics {
  long frames = 0;
  long tracked = 0;
  long failed = 0;  // frames that reset tracking (vo::is_failure)
  /// The failures by reason (vo::FrameOutcome).
  long dark = 0, blurred = 0, no_depth = 0, too_few_features = 0, too_few_inliers = 0,
       high_reprojection = 0;
  long windows = 0;   // measurements sent
  long attached = 0;  // accepted by the estimator
  long refused = 0;   // refused by the estimator (any AttachResult but kAttached)
  long pending = 0;   // still on their way when the run ended (the last 167 ms)
  double mean_inliers = 0.0;
  double vo_ms_per_frame = 0.0;
};

struct RunResult {
  std::string config = "imu-lo";
  std::string imu;
  double duration_s = 0.0;  // simulated
  double distance_m = 0.0;  // path integral of the true base
  double wall_s = 0.0;      // simulation + estimation (+ rendering and VO: shared by the runs)
  eval::DdtResult ddt;
  eval::AbsoluteTrajectoryError ate;
  eval::RelativePoseError rpe;  // over 1 s
  // Eq. 11 once per full laser sweep (Experiment 2): in the first sweep's frame, as the paper
  // measures it against its prior map; and in the truth's world (the estimate's world turned
  // and moved onto it at the start), where an error of the first sweep counts at every one.
  eval::PoseErrorSummary eq11;
  eval::PoseErrorSummary eq11_truth_world;
  double velocity_rms = 0.0;  // m/s, base frame
  EstimatorCounters counters;
  /// The start-up levelling of the IMU mount (InitParams::level_mount_from_feet), and the true
  /// base's tilt from the estimated one at the first running tick.
  MountLevelling mount_levelling;
  double tilt_after_init_deg = 0.0;
  VoRunStatistics vo;
  AicpRunStatistics aicp;
  std::vector<AicpSweepRecord> aicp_sweeps;  // IMU-LO-AICP, IMU-LO-VO-AICP: every sweep
  std::vector<VoWindowRecord> vo_windows;    // IMU-LO-VO, IMU-LO-VO-AICP: every window sent
  /// Mean distance by which the applied corrections moved the published position (m per
  /// correction, from the tick before the correction reached the estimator to when its
  /// re-filtering reached the head); 0 without corrections.
  double correction_magnitude_m = 0.0;
  std::vector<eval::PosePoint> estimate, truth;  // 100 Hz
};

/// AICP's alpha (eq. 7-9) in a run, per range sigma of the simulated LIDAR.
inline constexpr double kAicpAlphaPerRangeSigma = 1.5;

/// The configurations a RunSpec may name.
bool is_known_config(const std::string& config);
bool config_uses_vo(const std::string& config);
bool config_uses_aicp(const std::string& config);

/// Runs `scenario` once per spec, all in one pass (one simulator per IMU, one camera, one LIDAR).
std::vector<RunResult> run_scenarios(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                                     const std::vector<RunSpec>& specs, const RunOptions& options);

/// Runs `scenario` with the IMU profile `imu` ("mems" or "fog"), IMU-LO.
RunResult run_scenario(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                       const std::string& imu, const RunOptions& options);

}  // namespace legato::tools
