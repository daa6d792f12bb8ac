#pragma once
// One SocketCAN interface opened as a raw socket (can(7)): identifier filters installed in the
// kernel, CAN FD, error frames, kernel or hardware receive timestamps converted to
// CLOCK_MONOTONIC, the kernel's per-socket drop counter (SO_RXQ_OVFL) and a non-blocking drain
// with recvmmsg(2).
//
// open() runs at start-up and throws BusError with a message that says what to do; drain() and
// send() run in the real-time thread: no allocation, no exception, one syscall per batch.
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "legato/drivers/can_bus.hpp"
#include "legato/drivers/can_frame.hpp"
#include "legato/drivers/receive_clock.hpp"
#include "legato/drivers/socketcan_types.hpp"

namespace legato::drivers {

class SocketCanBus final : public CanBus {
 public:
  static constexpr std::size_t kBatch = 32;  // frames per recvmmsg call

  /// Opens, checks and configures the socket. Throws BusError: "can3: no such network interface
  /// (ip link show)", "can3 is down: ip link set can3 up", "can3 is not a CAN interface",
  /// "can0: CAN FD requested but the interface MTU is 16 ...".
  explicit SocketCanBus(BusOptions options);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Reads every frame queued now (up to out.size()) without blocking; error frames are parsed
  /// into the state and statistics and also returned (error = true). Returns the count.
  std::size_t drain(std::span<CanFrame> out) override;
  /// Queues one frame; false (counted) when the queue is full or the bus down.
  bool send(const CanFrame& frame) override;
  /// One sendmmsg(2) for the whole batch (up to kBatch frames per call).
  std::size_t send_batch(std::span<const CanFrame> frames) override;

  [[nodiscard]] int fd() const override { return fd_; }
  [[nodiscard]] const std::string& interface() const override { return options_.interface; }
  [[nodiscard]] const BusOptions& options() const { return options_; }
  [[nodiscard]] BusState state() const override { return state_; }
  [[nodiscard]] const BusStatistics& statistics() const override { return stats_; }
  /// Start-up notes that are not errors (e.g. SO_RCVBUFFORCE refused, SO_RCVBUF used).
  [[nodiscard]] const std::vector<std::string>& warnings() const override { return warnings_; }

 private:
  struct RxSlot;
  void configure();
  TimeNs to_monotonic(const void* msg, TimeNs now_mono, TimeNs realtime_minus_mono);

  BusOptions options_;
  int fd_ = -1;
  BusState state_ = BusState::kActive;
  BusStatistics stats_{};
  TimeNs hw_offset_ns_ = 0;  // MONOTONIC - hardware clock (lower envelope)
  TimeNs hw_offset_updated_ns_ = 0;
  bool hw_offset_valid_ = false;
  RealtimeOffset realtime_offset_;  // REALTIME - MONOTONIC, measured after each recvmmsg
  ReceiveOrder order_;              // the frames' receive times, never backwards
  std::vector<std::string> warnings_;
  RxSlot* slots_ = nullptr;  // kBatch receive buffers, allocated once in the constructor
};

}  // namespace legato::drivers
