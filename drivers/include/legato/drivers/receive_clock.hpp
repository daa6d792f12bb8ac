#pragma once
// The kernel's software receive stamps (SO_TIMESTAMPING, CLOCK_REALTIME) put on CLOCK_MONOTONIC,
// the clock of the tick; shared by SocketCanBus and CannelloniBus. Both run in the real-time
// thread: no allocation, only vDSO clock reads.
#include <limits>

#include "legato/estimator/types.hpp"

namespace legato::drivers {

/// REALTIME - MONOTONIC and how well it is known. Each measurement reads REALTIME between two
/// MONOTONIC reads and is worth +- half their gap: a preemption between the reads (hundreds of us
/// on a loaded host) would otherwise shift every stamp of a batch. NTP slews both clocks alike,
/// so the offset only moves when the wall clock is stepped. The estimate is kept while new
/// measurements agree with it within their gaps, and replaced by a tighter one or by a tight one
/// that disagrees (a step). A loose measurement never replaces it.
class RealtimeOffset {
 public:
  /// Half gaps above this are loose.
  static constexpr TimeNs kTightHalfGapNs = 5'000;

  /// Reads the clocks (the best of up to three reads) and accepts the tightest reading. Returns
  /// the MONOTONIC time of the last read: when the batch it follows was read.
  TimeNs measure();
  /// One measurement: REALTIME - MONOTONIC = estimate +- half_gap.
  void accept(TimeNs estimate, TimeNs half_gap);

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] TimeNs offset() const { return offset_; }
  [[nodiscard]] TimeNs error() const { return error_; }

 private:
  TimeNs offset_ = 0;
  TimeNs error_ = 0;
  bool valid_ = false;
};

/// One socket's receive times, kept in the order the kernel queued the frames. A stamp earlier
/// than the last one given (the offset replaced by a tighter reading between two batches) is
/// raised to it; a stamp after the read (the wall clock stepped while the frame waited) is
/// lowered to the read time. Both moves are at most the offset's change.
class ReceiveOrder {
 public:
  TimeNs place(TimeNs stamp, TimeNs read_mono) {
    TimeNs t = stamp > read_mono ? read_mono : stamp;
    if (t < last_) t = last_;
    last_ = t;
    return t;
  }

 private:
  TimeNs last_ = std::numeric_limits<TimeNs>::min();
};

}  // namespace legato::drivers
