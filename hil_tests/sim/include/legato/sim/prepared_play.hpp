#pragma once
// What `legato-sim play` makes before it plays (the run simulated at the sample rate, its camera
// frames rendered, its LIDAR lines cast), saved to a folder and loaded back: `--prepared DIR`.
// The HIL VM emulates its CPU; a run prepared on the host is played there without simulating
// and rendering it again (hil_tests/vm/README.md). A folder holds one run and the key it was made
// with; a run made with another key is not loaded.
#include <string>
#include <vector>

#include "legato/estimator/samples.hpp"
#include "legato/sim/spinning_lidar.hpp"

namespace legato::sim {

/// One sample of the run: what the devices send, and the truth.
struct PlayTick {
  ImuSample imu;
  JointSample joints;
  Vec3 position;
  Quat orientation;
};

/// A frame of the camera stream: rendered at sample `tick`, its images written ahead.
struct PlayFrame {
  long tick = 0;
  double ambient = 0.0, blur_px = 0.0;
};

struct PreparedPlay {
  std::vector<PlayTick> ticks;
  std::vector<PlayFrame> frames;       // their images are in the camera stream's folder
  std::vector<LidarScan> lidar_lines;  // times from the run's start
  double distance_m = 0.0;
};

/// FNV-1a (64 bits, hex) of a file's bytes; with `skip_shm_name`, of its lines but those whose
/// first word is `shm_name:` (a config's shared-memory name names the run, not the robot). Throws
/// std::runtime_error when the file cannot be read.
std::string file_digest(const std::string& path, bool skip_shm_name);

/// Writes `run` to `dir` (replacing what was there) under `key`, with the images of the camera
/// stream folder `camera_dir` (none when empty). Throws std::runtime_error when it cannot.
void save_prepared_play(const std::string& dir, const std::string& key, const PreparedPlay& run,
                        const std::string& camera_dir);

/// Reads the run of `dir` into `run` and copies its images into `camera_dir` (when not empty).
/// False, with the reason in `why`, when `dir` holds no run, one made with another key, or an
/// unreadable one; `run` is then left empty.
bool load_prepared_play(const std::string& dir, const std::string& key, PreparedPlay& run,
                        const std::string& camera_dir, std::string& why);

}  // namespace legato::sim
