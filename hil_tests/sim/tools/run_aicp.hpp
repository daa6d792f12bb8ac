#pragma once
// AICP in a legato-sim run (IMU-LO-AICP, IMU-LO-VO-AICP): the spinning LIDAR's line scans are
// accumulated over a spindle half-revolution with the run's own online estimate (what the state
// stream would carry to the perception computer; with place_with_odometry its velocity
// integrated, moved into the world by the published pose at the sweep's end), aligned by AICP
// (perception_link/aicp), and an aligned sweep becomes an AICP correction: the base pose in the
// estimator's world at the end of the sweep, with its covariance (paper §V-C).
#include <cstdint>
#include <optional>
#include <vector>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/aicp/odometry_track.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "legato/estimator/correction.hpp"
#include "legato/estimator/estimator.hpp"

namespace legato::tools {

struct AicpRunStatistics {
  long lines = 0;
  long sweeps = 0;          // half-revolutions accumulated
  long aligned = 0;         // passed eq. 7-9 and the alignability test: sent
  long partial = 0;         // of which aligned in part (AicpParams::partial_alignment)
  long references = 0;      // became the reference (the first, or after a reset)
  long residual_high = 0;   // eq. 7-9 failed
  long degenerate = 0;      // not alignable
  long no_matches = 0;      // too few reading points near the reference
  long too_few_points = 0;  // empty or tiny after filtering
  long forced_updates = 0;  // the reference became the last aligned sweep (overlap below 11 %,
                            // or eq. 7-9 refused the sweep against the old reference)
  long returns = 0;         // the reference became a kept one nearer the sweep (keyframes)
  long keyframes = 0;       // an aligned sweep became the reference (AicpParams::
                            // keyframe_spacing_m from every other)
  long lines_without_pose = 0;
  long attached = 0;          // accepted by the estimator
  long refused = 0;           // refused by the estimator
  long pending = 0;           // on their way when the run ended
  double mean_overlap = 0.0;  // of the alignments tried
  double min_overlap_aligned = 1.0;
  double mean_iterations = 0.0;
  double ms_per_alignment = 0.0;   // wall clock, this machine
  double mean_correction_m = 0.0;  // |t| of the ICP's correction of the estimator's pose
};

/// One sweep as AICP took it (aicp_sweeps.csv, docs/aicp.md): AICP's result, the pose the sweep
/// was placed with and (filled in by the run, which has the truth) how far that pose and the
/// ICP's were from the true one.
struct AicpSweepRecord {
  std::int64_t end_ns = 0;  // the sweep's last line: the time of its pose
  aicp::AicpResult result;
  Vec3 reading_position = Vec3::Zero();  // the estimator's pose the sweep was placed with
  double reading_error_m = 0.0;          // |reading - truth|, in the truth's world
  double icp_error_m = 0.0;              // |icp_position() - truth|

  [[nodiscard]] bool sent() const { return result.outcome == aicp::AicpOutcome::kAligned; }
  /// Where the ICP put the sweep, sent or refused (eq. 7-9, alignability); else the reading's.
  [[nodiscard]] Vec3 icp_position() const {
    const bool icp_ran = sent() || result.outcome == aicp::AicpOutcome::kResidualTooHigh ||
                         result.outcome == aicp::AicpOutcome::kDegenerate;
    return icp_ran ? Vec3(result.R_correction * reading_position + result.t_correction)
                   : reading_position;
  }
};

class RunAicp {
 public:
  RunAicp(const aicp::LidarGeometry& geometry, const aicp::AicpParams& params);

  /// The published state of a running tick: the pose the lines are placed with.
  void record_state(const BaseStateEstimate& e);
  /// A line scan the recorded states cover; the correction when it completes a sweep that aligns.
  std::optional<Correction> add_line(const aicp::LineScan& line);
  /// Statistics so far (means finalised).
  [[nodiscard]] AicpRunStatistics statistics() const;
  /// Every sweep processed so far (the truth errors are left at 0 here).
  [[nodiscard]] const std::vector<AicpSweepRecord>& sweeps() const { return sweeps_; }

 private:
  aicp::AicpParams params_;
  aicp::OdometryTrack track_;  // the published states, and their velocity integrated
  aicp::ScanAccumulator accumulator_;
  aicp::AicpRegistrar registrar_;
  AicpRunStatistics stats_;
  std::vector<AicpSweepRecord> sweeps_;
  double sum_overlap_ = 0.0, sum_iterations_ = 0.0, sum_s_ = 0.0, sum_correction_ = 0.0;
  long tried_ = 0;
  std::uint32_t next_sequence_ = 1;
};

}  // namespace legato::tools
