#pragma once
// The state stream as legato-perception receives it (on the link's receive thread), kept for the
// VO's motion prior: the base pose at a frame's capture time, interpolated between the two
// states around it (paper §V-B: the gyro-integrated attitude is a better rotation prior than
// image alignment on a robot with a good IMU). Non-real-time; a mutex guards the ring.
#include <array>
#include <cstdint>
#include <mutex>

#include "legato/vo/visual_odometry.hpp"
#include "legato/wire/messages.hpp"

namespace legato::perception {

class StatePriorBuffer {
 public:
  /// States must come in time order (older or equal ones are ignored: reordered datagrams).
  void push(const wire::StateStream& s);
  /// The base pose at t_ns (our clock) from the two states around it, at most max_gap_ns apart;
  /// false when the stream does not cover t_ns (not started, stopped, or a gap).
  bool pose_at(std::int64_t t_ns, vo::BasePosePrior& out) const;
  [[nodiscard]] std::int64_t latest_ns() const;
  /// The time of the first state received from a running estimator (0: none yet). A VO window
  /// that begins before it would be refused by legato (its history does not reach back there).
  [[nodiscard]] std::int64_t running_since_ns() const;
  [[nodiscard]] std::uint64_t received() const;

  static constexpr std::int64_t kMaxGapNs = 50'000'000;  // 10 states at 200 Hz

 private:
  static constexpr std::size_t kCapacity = 2048;  // > 10 s at 200 Hz
  mutable std::mutex mutex_;
  std::array<wire::StateStream, kCapacity> ring_{};
  std::size_t head_ = 0;  // next write
  std::size_t size_ = 0;
  std::uint64_t received_ = 0;
  std::int64_t running_since_ns_ = 0;
};

}  // namespace legato::perception
