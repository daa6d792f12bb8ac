#include "run_aicp.hpp"

#include <algorithm>
#include <chrono>
#include <string>

namespace legato::tools {

RunAicp::RunAicp(const aicp::LidarGeometry& geometry, const aicp::AicpParams& params)
    : params_(params), accumulator_(geometry, params), registrar_(geometry, params) {}

void RunAicp::record_state(const BaseStateEstimate& e) {
  track_.push(e.time_ns, e.orientation, e.position, e.velocity);
}

std::optional<Correction> RunAicp::add_line(const aicp::LineScan& line) {
  ++stats_.lines;
  std::string why;
  // The published pose, or (place_with_odometry) the odometry position with it.
  const aicp::PoseLookup lookup = [this](std::int64_t t, Mat3& R, Vec3& p) {
    if (!track_.odometry_at(t, R, p)) return false;
    if (params_.place_with_odometry) return true;
    Vec3 offset;
    if (!track_.world_offset_at(t, offset)) return false;
    p += offset;
    return true;
  };
  const aicp::LineResult lr = accumulator_.add(line, lookup, why);
  if (lr == aicp::LineResult::kNoPose) ++stats_.lines_without_pose;
  if (lr != aicp::LineResult::kCompleted) return std::nullopt;
  ++stats_.sweeps;
  aicp::Reading reading = accumulator_.take();
  if (params_.place_with_odometry) {
    Vec3 offset;
    if (!track_.world_offset_at(reading.end_ns, offset)) {
      ++stats_.lines_without_pose;
      return std::nullopt;
    }
    aicp::translate(reading, offset);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const aicp::AicpResult res = registrar_.process(reading);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.reference_returned) {
    ++stats_.returns;
  } else if (res.reference_updated) {
    ++stats_.forced_updates;
  }
  if (res.became_keyframe) ++stats_.keyframes;
  AicpSweepRecord rec;
  rec.end_ns = reading.end_ns;
  rec.result = res;
  rec.reading_position = reading.p_w_b;
  sweeps_.push_back(rec);
  switch (res.outcome) {
    case aicp::AicpOutcome::kReferenceSet:
    case aicp::AicpOutcome::kReferenceReset:
      ++stats_.references;
      return std::nullopt;
    case aicp::AicpOutcome::kTooFewPoints:
    case aicp::AicpOutcome::kInvalidInput:
      ++stats_.too_few_points;
      return std::nullopt;
    default:
      break;
  }
  ++tried_;
  sum_overlap_ += res.overlap;
  sum_iterations_ += res.iterations;
  sum_s_ += s;
  switch (res.outcome) {
    case aicp::AicpOutcome::kResidualTooHigh:
      ++stats_.residual_high;
      return std::nullopt;
    case aicp::AicpOutcome::kDegenerate:
      ++stats_.degenerate;
      return std::nullopt;
    case aicp::AicpOutcome::kNoMatches:
      ++stats_.no_matches;
      return std::nullopt;
    default:
      break;
  }
  ++stats_.aligned;
  if (res.weak_directions > 0) ++stats_.partial;
  stats_.min_overlap_aligned = std::min(stats_.min_overlap_aligned, res.overlap);
  sum_correction_ += (res.p_w_b - reading.p_w_b).norm();
  Correction c;
  c.source = CorrectionSource::kAicp;
  c.sequence = next_sequence_++;
  c.t_end_ns = res.capture_ns;
  c.translation = res.p_w_b;
  c.rotation = Quat(res.R_w_b).normalized();
  c.covariance = res.covariance;
  return c;
}

AicpRunStatistics RunAicp::statistics() const {
  AicpRunStatistics s = stats_;
  if (tried_ > 0) {
    s.mean_overlap = sum_overlap_ / static_cast<double>(tried_);
    s.mean_iterations = sum_iterations_ / static_cast<double>(tried_);
    s.ms_per_alignment = 1e3 * sum_s_ / static_cast<double>(tried_);
  }
  if (s.aligned > 0) s.mean_correction_m = sum_correction_ / static_cast<double>(s.aligned);
  if (s.aligned == 0) s.min_overlap_aligned = 0.0;
  return s;
}

}  // namespace legato::tools
