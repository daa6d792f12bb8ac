#pragma once
// The LIDAR of a recorded legato dataset (`legato-sim record`, docs/dataset.md): the geometry from
// dataset.yaml's lidar section, one row per 40 Hz line scan in lidar/scans.csv (index, start_ns,
// beam_period_ns, spindle_angle_start_rad, spindle_rate_rad_s, beams) and the ranges of every
// line, in order, as little-endian float32 in lidar/ranges.f32 (0 = no return).
//
// The reader checks the files: a malformed row (its beam count unknown, the ranges of the lines
// after it cannot be found) or a ranges file that ends inside a line ends the reading with the
// reason. The lines' contents (the beam count against the geometry, times in order, the beam
// period and spindle rate, non-finite or out-of-window ranges) are the accumulator's to refuse
// and count (ScanAccumulator::add).
//
// A live stream (`legato-sim play --lidar-stream DIR`: dataset.yaml says `live: true`) is read as
// it grows: a line counts once its row's newline is there (the writer appends the ranges first),
// a row `end` ends it, and a stream with no new line for the idle timeout has stopped (the
// reading ends with that reason).
#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "legato/aicp/lidar_geometry.hpp"

namespace legato::aicp {

struct LidarDatasetInfo {
  LidarGeometry geometry;
  double scan_rate_hz = 40.0;
  double min_range_m = 0.5;
  double max_range_m = 30.0;
  double spindle_rpm = 10.0;
  std::size_t lines = 0;  // rows in scans.csv (0 for a live stream)
  bool live = false;      // a stream being written: its times are on CLOCK_MONOTONIC already
};

enum class LidarRead : std::uint8_t { kLine, kEnd };

class LidarDatasetReader {
 public:
  /// nullptr with the reason when dir has no readable lidar section, scans.csv or ranges.f32.
  static std::unique_ptr<LidarDatasetReader> open(const std::string& dir, std::string& error);

  [[nodiscard]] const LidarDatasetInfo& info() const { return info_; }
  /// The next line into `out` (its ranges vector is reused). kEnd: the last line was read, or
  /// (`error` set) the files end in a way the lines after cannot be read from.
  LidarRead next(LineScan& out, std::string& error);
  [[nodiscard]] std::size_t lines_read() const { return read_; }
  /// Live stream: next() returns kEnd soon after *stop becomes true.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  /// Live stream: no new line for this long ends the reading (it stopped without its end row).
  void set_idle_timeout(double seconds) { idle_timeout_s_ = seconds; }

 private:
  LidarDatasetReader() = default;
  /// The next whole row of scans.csv, if there is one yet (a partial row is read again later).
  bool read_row(std::string& line);
  LidarDatasetInfo info_;
  std::string scans_path_;
  std::ifstream scans_;
  std::ifstream ranges_;
  std::size_t row_ = 0;  // rows of scans.csv taken, header excluded
  std::size_t read_ = 0;
  std::string bytes_;  // one line's ranges as read
  const std::atomic<bool>* stop_ = nullptr;
  double idle_timeout_s_ = 20.0;
  bool end_seen_ = false;
};

}  // namespace legato::aicp
