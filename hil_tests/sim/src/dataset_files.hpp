#pragma once
// The file writers shared by `legato-sim record` (dataset_writer.cpp) and the live camera stream
// and LIDAR streams of `legato-sim play` (camera_stream.cpp, lidar_stream.cpp): both write legato's
// dataset layout (docs/dataset.md).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/stereo_camera.hpp"

namespace legato::sim::files {

/// An fopen'ed file that closes itself and reports write errors (std::runtime_error naming
/// `what` and the path).
class File {
 public:
  File(const std::string& path, const char* mode, const char* what = "record_dataset");
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();
  std::FILE* get() { return f_; }
  /// Closes the file; throws when a write or the close failed.
  void close();

 private:
  std::string path_;
  std::string what_;
  std::FILE* f_;
};

/// Writes `,` (when `comma`) and the shortest decimal text that reads back as the same double
/// (std::to_chars): a recorded stream read back gives the estimator the simulator's exact bits.
void write_exact(std::FILE* f, double v, bool comma = true);

/// An 8-bit binary PGM (P5).
void write_pgm8(const std::string& path, int w, int h, const std::vector<std::uint8_t>& px);
/// A 16-bit binary PGM (P5, big-endian) of depth in mm (0 = none); `scratch` is reused.
void write_pgm16_mm(const std::string& path, int w, int h, const std::vector<float>& depth,
                    std::vector<std::uint8_t>& scratch);
/// The `camera:` section of dataset.yaml (intrinsics, rate, latency, depth noise, mounting).
void write_camera_yaml(std::FILE* f, const StereoCameraSpec& spec);
/// Frame `index`'s row of camera/frames.csv (its images: grey/NNNNNN.pgm, depth/NNNNNN.pgm).
void write_frame_row(std::FILE* f, long index, std::int64_t capture_ns, std::int64_t arrival_ns,
                     double ambient, double blur_px);
/// Frame `index`'s image file name, NNNNNN.pgm.
std::string frame_file_name(long index);
/// The header row of camera/frames.csv.
inline constexpr const char* kFramesCsvHeader =
    "index,capture_ns,arrival_ns,ambient,blur_px,grey,depth\n";

/// The `lidar:` section of dataset.yaml (rate, beams, field of view, range, spindle).
void write_lidar_yaml(std::FILE* f, const SpinningLidarSpec& spec);
/// Line `index`'s row of lidar/scans.csv (its ranges: the next beams x 4 bytes of ranges.f32).
void write_scan_row(std::FILE* f, long index, const LidarScan& scan);
/// A line's ranges as little-endian float32, appended to lidar/ranges.f32.
void write_lidar_ranges(std::FILE* f, const std::vector<float>& ranges);
/// The header row of lidar/scans.csv.
inline constexpr const char* kScansCsvHeader =
    "index,start_ns,beam_period_ns,spindle_angle_start_rad,spindle_rate_rad_s,beams\n";

}  // namespace legato::sim::files
