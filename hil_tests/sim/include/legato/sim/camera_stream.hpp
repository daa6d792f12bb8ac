#pragma once
// The simulated camera as a live stream for legato-perception (docs/simulator.md): a folder in
// legato's dataset layout, camera part only (dataset.yaml with `live: true`, camera/grey,
// camera/depth, camera/frames.csv), where each frame's row is appended to frames.csv at the
// frame's arrival time (capture + the camera's latency), with its times on this computer's
// CLOCK_MONOTONIC: the clock legato maps its devices' sample times onto. A row `end` closes the
// stream. The images are written ahead (rendering is far slower than real time in the emulated
// HIL VM); a frame exists for the reader only once its row is there.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "legato/sim/stereo_camera.hpp"

namespace legato::sim {

class CameraStreamWriter {
 public:
  /// Creates `dir` (emptied of an earlier stream's camera/ and dataset.yaml) for frames of
  /// `spec`. Throws std::runtime_error when it cannot be written.
  CameraStreamWriter(std::string dir, const StereoCameraSpec& spec);
  CameraStreamWriter(const CameraStreamWriter&) = delete;
  CameraStreamWriter& operator=(const CameraStreamWriter&) = delete;
  ~CameraStreamWriter();

  /// Writes frame `index`'s images (not yet visible to the reader).
  void write_images(long index, const CameraFrame& frame);
  /// Opens the stream: frames.csv with its header, then dataset.yaml (its presence says the
  /// stream is ready).
  void open();
  /// Makes frame `index` visible: its row, flushed, with the given CLOCK_MONOTONIC times.
  void publish(long index, std::int64_t capture_ns, std::int64_t arrival_ns, double ambient,
               double blur_px);
  /// The `end` row: the reader stops after the frames published so far.
  void finish();

 private:
  std::string dir_;
  StereoCameraSpec spec_;
  std::FILE* frames_ = nullptr;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace legato::sim
