// REALTIME - MONOTONIC for the buses' receive stamps: see receive_clock.hpp.
#include "legato/drivers/receive_clock.hpp"

#include <time.h>

#include "bus_common.hpp"
#include "legato/drivers/socketcan_types.hpp"

namespace legato::drivers {

TimeNs RealtimeOffset::measure() {
  TimeNs best = 0;
  TimeNs best_half_gap = 0;
  TimeNs last_mono = 0;
  for (int k = 0; k < 3; ++k) {
    const TimeNs m1 = monotonic_now_ns();
    timespec r{};
    clock_gettime(CLOCK_REALTIME, &r);
    const TimeNs m2 = monotonic_now_ns();
    const TimeNs half_gap = (m2 - m1) / 2 + 1;
    if (k == 0 || half_gap < best_half_gap) {
      best = detail::to_ns(r) - (m1 + (m2 - m1) / 2);
      best_half_gap = half_gap;
    }
    last_mono = m2;
    if (best_half_gap < 1'000) break;
  }
  accept(best, best_half_gap);
  return last_mono;
}

void RealtimeOffset::accept(TimeNs estimate, TimeNs half_gap) {
  if (valid_ && half_gap > kTightHalfGapNs) return;
  const bool agrees =
      valid_ && estimate - half_gap <= offset_ + error_ && estimate + half_gap >= offset_ - error_;
  if (!agrees || half_gap < error_) {
    offset_ = estimate;
    error_ = half_gap;
    valid_ = true;
  }
}

}  // namespace legato::drivers
