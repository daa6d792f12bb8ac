// SocketCAN raw socket: see socketcan_bus.hpp. Linux can(7), socket(7) and timestamping docs give
// the options used here.
#include "legato/drivers/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "bus_common.hpp"
#include "error_frames.hpp"
#include "socket_options.hpp"

namespace legato::drivers {
namespace {

using detail::errno_text;
using detail::kNsPerS;
using detail::to_ns;

// The hardware-clock offset may only rise this fast (ns per s): the lower envelope of
// (receive-read time - hardware stamp) follows a drifting controller clock without jumping up
// on a frame that waited in the queue.
constexpr TimeNs kHwOffsetCreepNsPerS = 20'000;

TimeNs clock_ns(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return to_ns(t);
}

}  // namespace

TimeNs monotonic_now_ns() { return clock_ns(CLOCK_MONOTONIC); }

const char* to_string(BusState s) {
  switch (s) {
    case BusState::kActive:
      return "active";
    case BusState::kWarning:
      return "warning";
    case BusState::kPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
    case BusState::kDown:
      return "down";
  }
  return "?";
}

// One receive buffer of the recvmmsg batch: the frame and room for the control messages
// (timestamps and the drop counter).
struct SocketCanBus::RxSlot {
  canfd_frame frame;
  alignas(cmsghdr)
      std::array<char, CMSG_SPACE(sizeof(scm_timestamping)) + CMSG_SPACE(sizeof(std::uint32_t)) +
                           CMSG_SPACE(sizeof(timespec)) + 64> control;
  iovec iov;
};

SocketCanBus::SocketCanBus(BusOptions options) : options_(std::move(options)) {
  const std::string& name = options_.interface;
  if (name.empty() || name.size() >= IFNAMSIZ)
    throw BusError("bad CAN interface name '" + name + "'");
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) {
    throw BusError(name + ": no such network interface (check `ip link show " + name +
                   "`; a USB or PCIe CAN adapter needs its kernel module, a test needs vcan)");
  }
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    throw BusError(
        name + ": cannot open a CAN_RAW socket: " + errno_text(err) +
        (err == EAFNOSUPPORT ? " (the kernel has no CAN support: modprobe can can-raw)" : ""));
  }
  try {
    configure();
  } catch (...) {
    close(fd_);
    fd_ = -1;
    throw;
  }
  slots_ = new RxSlot[kBatch];
}

SocketCanBus::~SocketCanBus() {
  delete[] slots_;
  if (fd_ >= 0) close(fd_);
}

void SocketCanBus::configure() {
  const std::string& name = options_.interface;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    throw BusError(name + " is not a CAN interface (link type " +
                   std::to_string(ifr.ifr_hwaddr.sa_family) + ")");
  }
  if (ioctl(fd_, SIOCGIFFLAGS, &ifr) != 0) {
    throw BusError(name + ": cannot read interface flags: " + errno_text(errno));
  }
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    throw BusError(name + " is down: bring it up first, e.g. `ip link set " + name +
                   " up type can bitrate 1000000` (vcan: `ip link set " + name + " up`)");
  }
  if (options_.fd) {
    if (ioctl(fd_, SIOCGIFMTU, &ifr) != 0) {
      throw BusError(name + ": cannot read the MTU: " + errno_text(errno));
    }
    if (ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      throw BusError(name + ": CAN FD requested but the interface MTU is " +
                     std::to_string(ifr.ifr_mtu) + ", not 72: enable FD (`ip link set " + name +
                     " type can bitrate 1000000 dbitrate 5000000 fd on`, vcan: `mtu 72`)");
    }
    const int on = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      throw BusError(name + ": CAN_RAW_FD_FRAMES refused: " + errno_text(errno));
    }
  }
  if (!options_.filters.empty()) {
    std::vector<can_filter> filters;
    filters.reserve(options_.filters.size());
    for (const CanFilter& f : options_.filters) {
      can_filter k{};
      k.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
      // Match the frame format and refuse remote frames, whatever the identifier mask.
      k.can_mask = (f.extended ? (f.mask & CAN_EFF_MASK) : (f.mask & CAN_SFF_MASK)) | CAN_EFF_FLAG |
                   CAN_RTR_FLAG;
      filters.push_back(k);
    }
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      throw BusError(name + ": CAN_RAW_FILTER refused: " + errno_text(errno));
    }
  }
  if (options_.error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) {
      throw BusError(name + ": CAN_RAW_ERR_FILTER refused: " + errno_text(errno));
    }
  }
  unsigned stamp_flags = 0;
  if (options_.timestamps != TimestampSource::kNone) {
    stamp_flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
    if (options_.timestamps == TimestampSource::kHardware) {
      stamp_flags |= SOF_TIMESTAMPING_RX_HARDWARE | SOF_TIMESTAMPING_RAW_HARDWARE;
    }
  }
  detail::set_receive_options(fd_, name, stamp_flags, options_.rx_buffer_bytes, warnings_);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(name.c_str()));
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    throw BusError(name + ": bind failed: " + errno_text(errno));
  }
}

TimeNs SocketCanBus::to_monotonic(const void* msg_ptr, TimeNs now_mono,
                                  TimeNs realtime_minus_mono) {
  const auto* msg = static_cast<const msghdr*>(msg_ptr);
  const scm_timestamping* stamps = nullptr;
  for (cmsghdr* c = CMSG_FIRSTHDR(msg); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(msg), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPING) {
      stamps = reinterpret_cast<const scm_timestamping*>(CMSG_DATA(c));
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      stats_.kernel_drops = drops;  // cumulative per socket
    }
  }
  if (options_.timestamps == TimestampSource::kNone || stamps == nullptr) return now_mono;
  if (options_.timestamps == TimestampSource::kHardware) {
    const TimeNs hw = to_ns(stamps->ts[2]);
    if (hw != 0) {
      const TimeNs candidate = now_mono - hw;
      if (!hw_offset_valid_) {
        hw_offset_ns_ = candidate;
        hw_offset_valid_ = true;
      } else {
        // Lower envelope with a bounded upward creep (see kHwOffsetCreepNsPerS).
        const TimeNs elapsed = now_mono - hw_offset_updated_ns_;
        const TimeNs allowed = hw_offset_ns_ + elapsed / kNsPerS * kHwOffsetCreepNsPerS +
                               (elapsed % kNsPerS) * kHwOffsetCreepNsPerS / kNsPerS;
        hw_offset_ns_ = candidate < allowed ? candidate : allowed;
      }
      hw_offset_updated_ns_ = now_mono;
      return hw + hw_offset_ns_;
    }
    ++stats_.hw_timestamp_missing;
  }
  const TimeNs sw = to_ns(stamps->ts[0]);
  return sw != 0 ? sw - realtime_minus_mono : now_mono;
}

std::size_t SocketCanBus::drain(std::span<CanFrame> out) {
  std::array<mmsghdr, kBatch> msgs{};
  std::size_t total = 0;
  while (total < out.size()) {
    const std::size_t want = std::min(kBatch, out.size() - total);
    for (std::size_t i = 0; i < want; ++i) {
      RxSlot& s = slots_[i];
      s.iov.iov_base = &s.frame;
      s.iov.iov_len = sizeof s.frame;
      msghdr& h = msgs[i].msg_hdr;
      h = msghdr{};
      h.msg_iov = &s.iov;
      h.msg_iovlen = 1;
      h.msg_control = s.control.data();
      h.msg_controllen = s.control.size();
    }
    const int n = recvmmsg(fd_, msgs.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) break;
      if (err == ENETDOWN) {
        ++stats_.interface_down;
        state_ = BusState::kDown;
      } else {
        ++stats_.read_errors;
      }
      break;
    }
    if (n == 0) break;
    ++stats_.drains;
    const TimeNs mono = realtime_offset_.measure();
    const TimeNs offset = realtime_offset_.offset();
    for (int i = 0; i < n; ++i) {
      const RxSlot& s = slots_[i];
      const unsigned bytes = msgs[static_cast<std::size_t>(i)].msg_len;
      CanFrame& f = out[total];
      if (bytes != CAN_MTU && bytes != CANFD_MTU) {
        ++stats_.rx_bad_size;
        continue;
      }
      f = CanFrame{};
      f.fd = bytes == CANFD_MTU;
      f.error = (s.frame.can_id & CAN_ERR_FLAG) != 0;
      f.extended = (s.frame.can_id & CAN_EFF_FLAG) != 0;
      f.remote = !f.fd && (s.frame.can_id & CAN_RTR_FLAG) != 0;
      f.id = f.error ? (s.frame.can_id & CAN_ERR_MASK)
                     : (f.extended ? s.frame.can_id & CAN_EFF_MASK : s.frame.can_id & CAN_SFF_MASK);
      f.bitrate_switch = f.fd && (s.frame.flags & CANFD_BRS) != 0;
      f.len = std::min<std::uint8_t>(s.frame.len, f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
      std::memcpy(f.data.data(), s.frame.data, f.len);
      f.rx_time_ns = order_.place(
          to_monotonic(&msgs[static_cast<std::size_t>(i)].msg_hdr, mono, offset), mono);
      if (f.error) {
        ++stats_.rx_error_frames;
        detail::apply_error_frame(f, state_, stats_);
      } else {
        ++stats_.rx_frames;
        if (f.fd) ++stats_.rx_fd_frames;
        stats_.last_rx_ns = f.rx_time_ns;
        // Traffic after bus-off or after the interface came back: the controller recovered.
        detail::apply_traffic(state_, stats_);
      }
      ++total;
    }
    if (static_cast<std::size_t>(n) < want) break;
  }
  return total;
}

namespace {
// The kernel's frame for `frame`; returns its size (CAN_MTU or CANFD_MTU).
std::size_t to_kernel(const CanFrame& frame, canfd_frame& k) {
  k = canfd_frame{};
  if (frame.error) {
    k.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else {
    k.can_id =
        frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
    if (frame.remote && !frame.fd) k.can_id |= CAN_RTR_FLAG;
  }
  const std::size_t max_len = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  k.len = static_cast<std::uint8_t>(std::min<std::size_t>(frame.len, max_len));
  if (frame.fd && frame.bitrate_switch) k.flags |= CANFD_BRS;
  std::memcpy(k.data, frame.data.data(), k.len);
  return frame.fd ? CANFD_MTU : CAN_MTU;
}
}  // namespace

bool SocketCanBus::send(const CanFrame& frame) {
  canfd_frame k{};
  const std::size_t size = to_kernel(frame, k);
  const ssize_t n = write(fd_, &k, size);
  if (n == static_cast<ssize_t>(size)) {
    ++stats_.tx_frames;
    return true;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
    ++stats_.tx_dropped;
  } else {
    ++stats_.tx_errors;
    if (n < 0 && errno == ENETDOWN) state_ = BusState::kDown;
  }
  return false;
}

std::size_t SocketCanBus::send_batch(std::span<const CanFrame> frames) {
  std::size_t sent = 0;
  std::array<canfd_frame, kBatch> kf{};
  std::array<iovec, kBatch> iov{};
  std::array<mmsghdr, kBatch> msgs{};
  while (sent < frames.size()) {
    const std::size_t n = std::min(kBatch, frames.size() - sent);
    for (std::size_t i = 0; i < n; ++i) {
      iov[i].iov_base = &kf[i];
      iov[i].iov_len = to_kernel(frames[sent + i], kf[i]);
      msgs[i] = mmsghdr{};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int done = sendmmsg(fd_, msgs.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (done <= 0) {
      const int err = errno;
      if (err == ENOBUFS || err == EAGAIN || err == EWOULDBLOCK) {
        stats_.tx_dropped += frames.size() - sent;
      } else {
        stats_.tx_errors += frames.size() - sent;
        if (err == ENETDOWN) state_ = BusState::kDown;
      }
      return sent;
    }
    stats_.tx_frames += static_cast<std::uint64_t>(done);
    sent += static_cast<std::size_t>(done);
  }
  return sent;
}

}  // namespace legato::drivers
