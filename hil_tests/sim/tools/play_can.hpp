#pragma once
// `legato-sim play`: the simulated robot on real CAN interfaces, in real time, in the device
// protocols of a legato configuration (its `drivers:` section): what the IMU and the joint
// drives of the robot would put on the buses. With faults on request, for the HIL tests.
#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/sim/scenarios.hpp"

namespace legato::tools {

/// A fault injected while playing (times in seconds from the first sample).
struct PlayFault {
  enum class Kind { kImuGap, kBusSilent, kGarbage, kBusOff, kErrorPassive } kind;
  double start_s = 0.0;
  double duration_s = 0.0;
  int bus = -1;          // kBusSilent / kBusOff / kErrorPassive: the bus index (config order)
  double rate_hz = 0.0;  // kGarbage: frames per second, spread over all buses
};

/// Parses "imu-gap@T:D", "bus-silent@T:D:BUS", "garbage@T:D:HZ", "bus-off@T:D:BUS",
/// "error-passive@T:D:BUS" (BUS: a bus name of the config). Empty string on success, else why.
std::string parse_play_fault(const std::string& text, const config::LegatoConfig& cfg,
                             PlayFault& out);

struct PlayOptions {
  double duration_s = 30.0;
  std::string imu = "mems";
  std::uint64_t seed = 1;
  double start_delay_s = 0.5;  // time for legato to open its sockets after we start
  std::string truth_csv;       // ground truth: CLOCK_MONOTONIC send time of each IMU sample
  std::vector<PlayFault> faults;
  bool vibration = true;
  double rate_hz = 1000.0;  // IMU and joint sample rate
  // The camera as a live stream for legato-perception (legato/sim/camera_stream.hpp): rendered
  // before playing, each frame published at its arrival time. Empty: no camera.
  std::string camera_stream_dir;
  int camera_width = 512, camera_height = 512;
  double camera_rate_hz = 10.0;
  // The spinning LIDAR as a live stream for legato-perception's AICP (legato/sim/lidar_stream.hpp):
  // simulated before playing, each line published at the end of its last beam. Empty: none.
  std::string lidar_stream_dir;
  // The streams end this long before the robot stops: what the perception computer sends about
  // their last frames and sweeps still reaches a running estimator (it attaches corrections in
  // its ticks; a robot keeps running).
  double stream_tail_s = 0.0;
  // `--prepared DIR`: the simulated run (samples, camera images, LIDAR lines) is loaded from
  // prepared_dir when it holds one made under prepared_key (prepared_play.hpp), else simulated
  // and saved there. With prepare_only, play_can returns then, without opening a bus.
  std::string prepared_dir;
  std::string prepared_key;
  bool prepare_only = false;
};

struct PlayResult {
  long samples = 0;
  long frames_sent = 0;
  long send_failures = 0;  // queue full (ENOBUFS) or interface down
  long garbage_sent = 0;
  long late_ticks = 0;  // ticks sent more than 1 ms after their time (the player fell behind)
  double max_lateness_ms = 0.0;
  double distance_m = 0.0;
  long camera_frames = 0;        // published to the camera stream
  double render_s = 0.0;         // wall-clock seconds simulating the run and rendering them, ahead
  long lidar_lines = 0;          // published to the LIDAR stream
  bool prepared_loaded = false;  // the run came from PlayOptions::prepared_dir
  std::string prepared_why;      // else why not (no run there, another key, unreadable)
};

/// Simulates the whole run first (so that the real-time part only sends), or loads it prepared,
/// then plays it.
/// Throws std::runtime_error (e.g. a bus that cannot be opened).
PlayResult play_can(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                    const PlayOptions& options);

}  // namespace legato::tools
