#pragma once
// The real-time loop of the `legato` binary. One thread:
//
//   wait (ppoll on every CAN socket, timeout = the IMU watchdog deadline)
//   drain every bus (recvmmsg): joint readings -> sample assembly, IMU frames -> samples
//   per IMU sample: attach the corrections waiting in their ring, assemble the joint sample,
//     estimator.tick() -- publish the prediction to shared memory at once (seqlock) -- then the
//     leg-odometry update and bounded re-filtering; push input, state and telemetry records
//   no sample by the deadline (1.5 IMU periods after the last): publish the last state flagged
//     kStateImuMissing, count it; the next sample is integrated with its true dt.
//
// After start-up nothing here allocates, locks or logs; the only syscalls are ppoll and recvmmsg.
#include <atomic>
#include <cstdint>

#include "legato/common/spsc_ring.hpp"
#include "legato/drivers/device_set.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/link/link_endpoint.hpp"
#include "legato/runtime/log_writer.hpp"
#include "legato/runtime/state_publisher.hpp"

namespace legato::runtime {

/// Corrections from the perception link (a non-RT thread pushes, the RT loop pops).
using CorrectionRing = SpscRing<Correction, 256>;

struct LoopOptions {
  double watchdog_periods = 1.5;   // IMU periods without a sample before kStateImuMissing
  double startup_timeout_s = 5.0;  // first IMU sample must arrive within this
  double duration_s = 0.0;         // stop after this long of running (0: until a signal)
};

struct LoopStatistics {
  std::uint64_t ticks = 0;
  std::uint64_t wakeups = 0;
  std::uint64_t watchdog_expiries = 0;  // kStateImuMissing publications
  std::uint64_t imu_outages = 0;        // distinct outages (first expiry of each)
  std::uint64_t corrections_popped = 0;
  std::uint64_t poll_errors = 0;
  bool imu_never_arrived = false;
};

class RtLoop {
 public:
  RtLoop(Estimator& estimator, drivers::DeviceSet& devices, StatePublisher& publisher,
         RuntimeRings& rings, CorrectionRing& corrections, const LoopOptions& options);

  /// Runs until `stop` is set, the duration is reached, or no IMU sample came at start-up.
  void run(const std::atomic<bool>& stop);

  /// The perception link's state stream: every `decimation`-th published state is pushed here
  /// (a full outbox drops it, counted by the ring). Call before run().
  void stream_states_to(link::StateOutbox* outbox, int decimation) {
    state_outbox_ = outbox;
    state_decimation_ = decimation < 1 ? 1 : static_cast<std::uint64_t>(decimation);
  }

  [[nodiscard]] const LoopStatistics& statistics() const { return stats_; }

 private:
  void tick(const drivers::ImuArrival& arrival, TimeNs wake_ns);
  void on_watchdog(TimeNs now_ns);
  void report_bus_changes(TimeNs now_ns);

  Estimator& estimator_;
  drivers::DeviceSet& devices_;
  StatePublisher& publisher_;
  RuntimeRings& rings_;
  CorrectionRing& corrections_;
  LoopOptions options_;
  LoopStatistics stats_{};
  JointSample joints_{};
  StateRecord last_{};
  bool in_outage_ = false;
  bool outage_reported_ = false;
  TimeNs last_outage_report_ns_ = INT64_MIN / 2;
  std::uint32_t last_fault_mask_ = 0;
  std::uint32_t last_stale_mask_ = 0;
  bool said_running_ = false;  // the event of the estimator's start (its mount levelling) pushed
  std::array<drivers::ImuArrival, 64> arrivals_{};
  link::StateOutbox* state_outbox_ = nullptr;
  std::uint64_t state_decimation_ = 1;
};

}  // namespace legato::runtime
