#include "legato/aicp/scan_accumulator.hpp"

#include <cmath>
#include <numbers>

namespace legato::aicp {

ScanAccumulator::ScanAccumulator(const LidarGeometry& geometry, const AicpParams& params)
    : geometry_(geometry), params_(params) {
  restart();
}

void ScanAccumulator::restart() {
  current_ = Reading{};
  started_ = false;
  complete_ = false;
}

LineResult ScanAccumulator::add(const LineScan& line, const PoseLookup& pose_at, std::string& why) {
  ++counters_.lines;
  if (complete_) restart();  // the last reading was not taken: it is dropped
  if (static_cast<int>(line.ranges.size()) != geometry_.beams || line.beam_period_ns <= 0 ||
      !std::isfinite(line.spindle_angle_start) || !std::isfinite(line.spindle_rate) ||
      line.spindle_rate <= 0.0) {
    ++counters_.lines_refused;
    why = "line scan with " + std::to_string(line.ranges.size()) + " beams (expected " +
          std::to_string(geometry_.beams) + "), beam period " +
          std::to_string(line.beam_period_ns) + " ns, spindle rate " +
          std::to_string(line.spindle_rate) + " rad/s";
    return LineResult::kRefused;
  }
  // The spindle angle may wrap at 2 pi: the step from the previous line, in (-pi, pi], must be
  // forward.
  const double step = started_ ? std::remainder(line.spindle_angle_start - last_angle_start_,
                                                2.0 * std::numbers::pi)
                               : 0.0;
  if (started_ && (line.start_ns <= last_start_ns_ || step <= 0.0)) {
    ++counters_.lines_refused;
    why = "line scan not after the previous one (time or spindle angle went back)";
    return LineResult::kRefused;
  }
  const std::int64_t span_ns = line.beam_period_ns * (geometry_.beams - 1);
  const std::int64_t mid_ns = line.start_ns + span_ns / 2;
  Mat3 R_w_b;
  Vec3 p_w_b;
  if (!pose_at(mid_ns, R_w_b, p_w_b)) {
    ++counters_.lines_without_pose;
    why = "no base pose at the line's time (the state stream does not cover it): the " +
          std::to_string(current_.lines) + " lines accumulated so far are dropped";
    restart();
    return LineResult::kNoPose;
  }
  // The angle swept since the first line's first beam, unwrapped.
  swept_to_line_ = started_ ? swept_to_line_ + step : 0.0;
  started_ = true;
  last_angle_start_ = line.spindle_angle_start;
  last_start_ns_ = line.start_ns;
  const double dt_beam = static_cast<double>(line.beam_period_ns) * 1e-9;
  const Vec3 origin = geometry_.sensor_in_world(R_w_b, p_w_b);
  for (int i = 0; i < geometry_.beams; ++i) {
    const auto r = static_cast<double>(line.ranges[static_cast<std::size_t>(i)]);
    if (!std::isfinite(r)) {
      ++counters_.beams_not_finite;
      continue;
    }
    if (r < params_.min_range_m || r > params_.max_range_m) {
      ++counters_.beams_out_of_range;
      continue;
    }
    const double a = line.spindle_angle_start + line.spindle_rate * dt_beam * i;
    const Vec3 p = origin + R_w_b * (r * geometry_.beam_direction_base(i, a));
    current_.points->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                             static_cast<float>(p.z())));
  }
  ++current_.lines;
  current_.end_ns = line.start_ns + span_ns;
  const double swept = swept_to_line_ + line.spindle_rate * dt_beam * (geometry_.beams - 1);
  if (swept >= std::numbers::pi) {
    // The pose at the end of accumulation: the time the alignment is reported for.
    if (!pose_at(current_.end_ns, current_.R_w_b, current_.p_w_b)) {
      current_.R_w_b = R_w_b;
      current_.p_w_b = p_w_b;
      current_.end_ns = mid_ns;
    }
    complete_ = true;
    ++counters_.clouds;
    return LineResult::kCompleted;
  }
  return LineResult::kAdded;
}

Reading ScanAccumulator::take() {
  Reading r = current_;
  restart();
  return r;
}

}  // namespace legato::aicp
