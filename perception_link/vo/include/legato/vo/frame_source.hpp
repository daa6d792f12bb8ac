#pragma once
// Recorded image sequences for legato-perception and the tests: a grey image and a depth image
// with capture times, from one of four folder layouts (docs/visual_odometry.md):
//   legato  `legato-sim record` (docs/dataset.md): camera/frames.csv, grey and 16-bit depth PGMs;
//           or a live stream (`legato-sim play --camera-stream`, dataset.yaml `live: true`):
//           frames.csv grows as frames arrive, their times on this computer's CLOCK_MONOTONIC
//   euroc   EuRoC MAV: mav0/cam0, mav0/cam1 with sensor.yaml; depth by StereoSGBM
//   kitti   KITTI odometry: calib.txt, image_l/, image_r/ (rectified); depth by StereoSGBM
//   tum     TUM RGB-D: rgb.txt, depth.txt (16-bit PNG, 5000 per metre), intrinsics.txt or the
//           freiburg1/2/3 calibration named by the folder
// A frame that cannot be read (missing or corrupt file, wrong size) is skipped with a message;
// the sequence goes on.
#include <atomic>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

#include "legato/vo/pinhole_camera.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace legato::vo {

struct SourceFrame {
  std::int64_t capture_ns = 0;
  std::string name;  // the file it came from, for messages
  cv::Mat grey;      // CV_8UC1
  cv::Mat depth;     // CV_32FC1, metres, 0 = none
};

struct SourceInfo {
  std::string layout;  // legato, euroc, kitti, tum
  PinholeCamera camera;
  CameraMounting mounting;     // the camera (rectified, for stereo) in the base/body frame
  double depth_noise_k = 0.0;  // sigma_z = k z^2 of one depth pixel
  double max_depth_m = 15.0;   // beyond this the depth is too coarse to use
  std::size_t frames = 0;      // 0 for a live stream (not known ahead)
  bool live = false;  // frames arrive in real time, capture times on CLOCK_MONOTONIC already
};

enum class ReadResult : std::uint8_t { kFrame, kSkipped, kEnd };

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  [[nodiscard]] const SourceInfo& info() const { return info_; }
  /// The next frame; kSkipped with `error` set when that frame could not be used. A live source
  /// waits for it; kEnd (with `error` saying why, when it is not the stream's end) when the
  /// stream ends, stops, or `stop` (set_stop_flag) is raised.
  virtual ReadResult next(SourceFrame& out, std::string& error) = 0;
  /// Frames a live source passed over because a newer one was already waiting (the reader fell
  /// behind the stream).
  [[nodiscard]] virtual std::uint64_t dropped() const { return 0; }
  /// How long a live source waits for a new frame before it takes the stream as stopped.
  virtual void set_idle_timeout(double /*seconds*/) {}
  /// A flag (e.g. set by a signal handler) that ends a live source's wait.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }

 protected:
  SourceInfo info_;
  const std::atomic<bool>* stop_ = nullptr;
};

/// Opens the sequence in `dir`, recognising its layout (or taking `layout` when not empty).
/// Returns null with `error` set when the folder is not a readable sequence.
std::unique_ptr<FrameSource> open_frame_source(const std::string& dir, const std::string& layout,
                                               std::string& error);

std::unique_ptr<FrameSource> open_legato_source(const std::string& dir, std::string& error);
std::unique_ptr<FrameSource> open_euroc_source(const std::string& dir, std::string& error);
std::unique_ptr<FrameSource> open_kitti_source(const std::string& dir, std::string& error);
std::unique_ptr<FrameSource> open_tum_source(const std::string& dir, std::string& error);

/// Reads an 8-bit grey image (colour is converted); empty with `error` on failure.
cv::Mat read_grey(const std::string& path, std::string& error);
/// Reads a 16-bit depth image as CV_32FC1 metres (`metres_per_unit`: 0.001 for mm, 1/5000 for
/// TUM); empty with `error` ("<path>: expected a 16-bit depth <format>") on failure.
cv::Mat read_depth16(const std::string& path, double metres_per_unit, const char* format,
                     std::string& error);

class StereoDepth;
/// A stereo source's frame: both images read, then rectified grey and depth from `stereo`.
/// kSkipped with `error` naming the file when either image cannot be used.
ReadResult read_stereo_frame(const std::string& left, const std::string& right, StereoDepth& stereo,
                             SourceFrame& out, std::string& error);

}  // namespace legato::vo
