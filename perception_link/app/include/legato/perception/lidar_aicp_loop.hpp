#pragma once
// legato-perception's AICP (paper §V-C): the LIDAR's line scans, one by one, from a recorded
// dataset or a live stream; each line placed in legato's world with the base pose at its time
// (from legato's state stream, or a pose file without the link); a spindle half-revolution
// aligned by the registrar; each aligned sweep sent as an AICP pose. Runs on a thread of its own
// beside the VO. Nothing here is real-time: it allocates, locks and prints.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "legato/aicp/aicp_registrar.hpp"
#include "legato/aicp/lidar_dataset.hpp"
#include "legato/aicp/scan_accumulator.hpp"
#include "legato/wire/messages.hpp"

namespace legato::perception {

struct LidarAicpHooks {
  /// The offset onto this computer's clock for a line of the source's clock (0 for a live
  /// stream); called once per line, the first call may fix it.
  std::function<std::int64_t(std::int64_t line_ns)> offset_for;
  /// The base pose at a time of this computer's clock; false when not covered. With
  /// world_offset_at, its position is the odometry one (aicp::OdometryTrack).
  aicp::PoseLookup pose_at;
  /// The published position less the odometry one at a time: moves a completed sweep into the
  /// world. Null: pose_at gives world positions already.
  std::function<bool(std::int64_t t_ns, Vec3& offset)> world_offset_at;
  /// The latest time the pose source covers (0: nothing yet); null for a pose file.
  std::function<std::int64_t()> covered_until;
  /// Sends an aligned sweep; false when the link's queue is full. Null: no link.
  std::function<bool(const wire::AicpPose&)> send;
  /// Replay a recording on this computer's clock (each line waits for its arrival time).
  bool realtime = false;
};

struct LidarAicpCounters {
  std::uint64_t lines = 0;
  std::uint64_t sweeps = 0;
  std::uint64_t outcomes[8] = {};  // by aicp::AicpOutcome
  std::uint64_t forced_updates = 0;
  std::uint64_t returns = 0;       // to a kept reference nearer the sweep (keyframes)
  std::uint64_t keyframes = 0;     // aligned sweeps that became the reference
  std::uint64_t partial = 0;       // aligned in part (AicpParams::partial_alignment)
  std::uint64_t pose_outages = 0;  // runs of lines the pose source did not cover
  std::uint64_t sent = 0, send_full = 0;
};

class LidarAicpLoop {
 public:
  /// `csv` (may be null): a row per sweep aligned or refused.
  LidarAicpLoop(aicp::LidarDatasetReader& reader, const aicp::AicpParams& params,
                LidarAicpHooks hooks, std::FILE* csv);
  /// Reads to the end of the source (or until *stop); messages to stderr.
  void run(const std::atomic<bool>& stop);
  /// The summary lines (stdout).
  void print_summary(std::FILE* out) const;
  [[nodiscard]] const LidarAicpCounters& counters() const { return counters_; }

  /// How long a line waits for the state stream to cover its last beam: the stream's latency
  /// (legato's tick, the 5 ms decimation, the network) with margin.
  static constexpr std::int64_t kStateWaitNs = 100'000'000;

 private:
  void wait_for_pose(std::int64_t t_ns, const std::atomic<bool>& stop) const;
  void process_sweep();

  aicp::LidarDatasetReader& reader_;
  aicp::ScanAccumulator accumulator_;
  aicp::AicpRegistrar registrar_;
  LidarAicpHooks hooks_;
  std::FILE* csv_;
  LidarAicpCounters counters_;
  std::uint32_t next_id_;
  bool in_outage_ = false;
  std::uint64_t outage_lines_ = 0;
  std::vector<double> ms_;
  std::vector<double> latency_ms_;  // sent: from the sweep's end to its send, this computer's clock
  double sum_overlap_ = 0.0, sum_iterations_ = 0.0, sum_correction_m_ = 0.0;
};

}  // namespace legato::perception
