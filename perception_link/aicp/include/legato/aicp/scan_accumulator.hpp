#pragma once
// Scan accumulation (paper §V-C): 40 Hz line scans assembled into a 3D cloud over a spindle
// half-revolution. Each beam is placed in the world with the base pose at its line's mid time
// (from legato's state stream) and its own spindle angle, inside the range window.
#include <functional>
#include <string>

#include "legato/aicp/aicp_params.hpp"
#include "legato/aicp/lidar_geometry.hpp"
#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

/// The base pose at a time; false when the state stream does not cover it.
using PoseLookup = std::function<bool(std::int64_t t_ns, Mat3& R_w_b, Vec3& p_w_b)>;

enum class LineResult : std::uint8_t {
  kAdded,      // part of the cloud being accumulated
  kCompleted,  // this line completed the half-revolution: take() the reading
  kNoPose,     // no base pose at the line's time: the partial cloud is dropped
  kRefused,    // a malformed line (wrong beam count, time or spindle angle not moving forward)
};

struct AccumulatorCounters {
  std::uint64_t lines = 0;
  std::uint64_t lines_refused = 0;
  std::uint64_t lines_without_pose = 0;
  std::uint64_t beams_out_of_range = 0;  // no return, or outside the range window
  std::uint64_t beams_not_finite = 0;
  std::uint64_t clouds = 0;
};

class ScanAccumulator {
 public:
  ScanAccumulator(const LidarGeometry& geometry, const AicpParams& params);

  /// Adds a line; `why` says what was wrong for kNoPose and kRefused.
  LineResult add(const LineScan& line, const PoseLookup& pose_at, std::string& why);
  /// The completed reading (after kCompleted); accumulation starts again with the next line.
  Reading take();
  [[nodiscard]] const AccumulatorCounters& counters() const { return counters_; }

 private:
  void restart();

  LidarGeometry geometry_;
  AicpParams params_;
  Reading current_;
  bool started_ = false;
  double last_angle_start_ = 0.0;  // the previous line's spindle angle at its first beam
  double swept_to_line_ = 0.0;     // unwrapped angle from the first line's to this line's start
  std::int64_t last_start_ns_ = 0;
  bool complete_ = false;
  AccumulatorCounters counters_;
};

}  // namespace legato::aicp
