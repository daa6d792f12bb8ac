// cannelloni CAN-over-UDP bus: see cannelloni_bus.hpp; the wire format is in docs/can_protocols.md
// (cannelloni's doc/udp_format.md, version 2). udp(7), socket(7) and the kernel's timestamping
// documentation give the socket options.
#include "legato/drivers/cannelloni_bus.hpp"

#include <arpa/inet.h>
#include <linux/can.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "bus_common.hpp"
#include "error_frames.hpp"
#include "legato/drivers/receive_clock.hpp"
#include "socket_options.hpp"

namespace legato::drivers {
namespace {

using detail::errno_text;
using detail::to_ns;

std::uint32_t read_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

void write_be32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

/// The smallest valid CAN FD length >= len (a controller pads a frame up to its DLC).
std::size_t fd_length_at_least(std::size_t len) {
  constexpr std::array<std::size_t, 7> kSteps = {12, 16, 20, 24, 32, 48, 64};
  if (len <= 8) return len;
  for (std::size_t s : kSteps) {
    if (len <= s) return s;
  }
  return 64;
}

/// Why one frame of a packet cannot be taken, or kOk.
enum class FrameCheck { kOk, kTruncated, kBadLength, kBadFrame };

/// Checks the frame at `pos` and sets `next` to the byte after it.
FrameCheck check_frame(const std::uint8_t* p, std::size_t size, std::size_t pos,
                       std::size_t& next) {
  if (size - pos < cannelloni::kFrameBaseBytes) return FrameCheck::kTruncated;
  const std::uint32_t id = read_be32(p + pos);
  const std::uint8_t len_byte = p[pos + 4];
  const bool fd = (len_byte & cannelloni::kFdLengthFlag) != 0;
  const std::size_t len = len_byte & ~cannelloni::kFdLengthFlag;
  std::size_t at = pos + cannelloni::kFrameBaseBytes;
  if (fd) {
    if (size - at < 1) return FrameCheck::kTruncated;
    at += 1;  // the FD flags byte
    if ((id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return FrameCheck::kBadFrame;
    if (!is_valid_fd_length(len)) return FrameCheck::kBadLength;
  } else if (len > kCanMaxData) {
    return FrameCheck::kBadLength;
  }
  // A remote frame's length is the DLC it asks for: no data bytes follow (cannelloni writes none).
  const std::size_t data = (id & CAN_RTR_FLAG) != 0 ? 0 : len;
  if (size - at < data) return FrameCheck::kTruncated;
  next = at + data;
  return FrameCheck::kOk;
}

}  // namespace

// Receive slots (datagram, sender, control messages), the send packets and the position of the
// datagram being decoded (drain() may stop inside a datagram when `out` is full).
struct CannelloniBus::Buffers {
  struct RxSlot {
    std::array<std::uint8_t, kMaxPacketBytes> data;
    sockaddr_in from;
    alignas(cmsghdr)
        std::array<char, CMSG_SPACE(sizeof(scm_timestamping)) + CMSG_SPACE(sizeof(std::uint32_t)) +
                             CMSG_SPACE(sizeof(timespec)) + 64> control;
    iovec iov;
  };
  std::array<RxSlot, kBatch> rx{};
  std::array<mmsghdr, kBatch> rx_msgs{};
  std::array<std::array<std::uint8_t, cannelloni::kMaxOneFramePacket>, kBatch> tx{};
  std::array<iovec, kBatch> tx_iov{};
  std::array<mmsghdr, kBatch> tx_msgs{};
  std::array<std::size_t, kBatch> tx_frame{};  // index in the caller's span of each packet
  sockaddr_in remote{};

  std::size_t count = 0;   // datagrams of the last recvmmsg
  std::size_t next = 0;    // the datagram being (or to be) decoded
  bool open = false;       // `next` is validated and partly decoded
  std::size_t cursor = 0;  // byte of its next frame
  std::size_t frames_left = 0;
  TimeNs packet_time = 0;  // its receive time, MONOTONIC
  TimeNs batch_mono = 0;   // MONOTONIC when the batch was read

  RealtimeOffset clock_offset;  // REALTIME - MONOTONIC, measured after each recvmmsg
  ReceiveOrder order;           // the packets' receive times, never backwards
};

CannelloniBus::CannelloniBus(CannelloniOptions options)
    : options_(std::move(options)), buffers_(std::make_unique<Buffers>()) {
  const auto local_ip = parse_ipv4(options_.local.address);
  if (!local_ip) {
    throw BusError("cannelloni: local address '" + options_.local.address +
                   "' is not a dotted IPv4 address (like 192.168.0.3) or localhost");
  }
  const auto remote_ip = parse_ipv4(options_.remote.address);
  if (!remote_ip) {
    throw BusError("cannelloni: remote address '" + options_.remote.address +
                   "' is not a dotted IPv4 address (like 192.168.0.3) or localhost");
  }
  const auto dotted = [](const std::array<std::uint8_t, 4>& ip) {
    return std::to_string(ip[0]) + "." + std::to_string(ip[1]) + "." + std::to_string(ip[2]) + "." +
           std::to_string(ip[3]);
  };
  options_.local.address = dotted(*local_ip);
  options_.remote.address = dotted(*remote_ip);
  name_ = "cannelloni:" + options_.local.text();
  if (is_any_address(options_.remote.address) || options_.remote.address == "255.255.255.255") {
    throw BusError(name_ + ": the remote must be the gateway's unicast address, not " +
                   options_.remote.address);
  }
  if (options_.remote.port == 0) throw BusError(name_ + ": the remote port must be 1..65535");
  if (options_.timestamps == TimestampSource::kHardware) {
    throw BusError(name_ +
                   ": hardware timestamps need a CAN controller's clock; a UDP bus has software "
                   "(the kernel's receive time of the datagram) or none");
  }
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw BusError(name_ + ": cannot open a UDP socket: " + errno_text(errno));
  try {
    configure(options_.local.address, options_.remote.address);
  } catch (...) {
    close(fd_);
    fd_ = -1;
    throw;
  }
}

CannelloniBus::~CannelloniBus() {
  if (fd_ >= 0) close(fd_);
}

void CannelloniBus::configure(const std::string& local_address, const std::string& remote_address) {
  Buffers& b = *buffers_;
  b.remote.sin_family = AF_INET;
  b.remote.sin_port = htons(options_.remote.port);
  if (inet_pton(AF_INET, remote_address.c_str(), &b.remote.sin_addr) != 1) {
    throw BusError(name_ + ": cannot use remote address " + remote_address);
  }
  detail::set_receive_options(
      fd_, name_,
      options_.timestamps == TimestampSource::kSoftware
          ? static_cast<unsigned>(SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE)
          : 0u,
      options_.rx_buffer_bytes, warnings_);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(options_.local.port);
  if (inet_pton(AF_INET, local_address.c_str(), &local.sin_addr) != 1) {
    throw BusError(name_ + ": cannot use local address " + local_address);
  }
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int err = errno;
    const std::string port = std::to_string(options_.local.port);
    switch (err) {
      case EADDRINUSE:
        throw BusError(name_ + ": UDP port " + port + " on " + local_address +
                       " is already in use (another legato, cannelloni or bus with this local "
                       "port? `ss -uanp 'sport = :" +
                       port + "'`)");
      case EADDRNOTAVAIL:
        throw BusError(name_ + ": " + local_address +
                       " is not an address of this host (`ip -4 addr`; 0.0.0.0 binds to all)");
      case EACCES:
        throw BusError(name_ + ": port " + port +
                       " is privileged (below 1024): use a higher port or CAP_NET_BIND_SERVICE");
      default:
        throw BusError(name_ + ": bind failed: " + errno_text(err));
    }
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len) == 0) {
    local_port_ = ntohs(bound.sin_port);
  } else {
    local_port_ = options_.local.port;
  }
  if (options_.local.port == 0) {
    options_.local.port = local_port_;
    name_ = "cannelloni:" + options_.local.text();
  }
}

void CannelloniBus::refuse(std::uint64_t& reason) {
  ++reason;
  ++stats_.packets_refused;
}

void CannelloniBus::track_sequence(std::uint8_t seq) {
  if (!rx_seq_valid_) {
    rx_seq_valid_ = true;
    rx_last_seq_ = seq;
    return;
  }
  const auto ahead = static_cast<std::uint8_t>(seq - rx_last_seq_);
  if (ahead == 0 || ahead > 128) {
    // Late or repeated. Three in a row: the sender started again (new numbering).
    ++stats_.reordered_packets;
    if (++rx_late_run_ >= 3) {
      rx_last_seq_ = seq;
      rx_late_run_ = 0;
    }
    return;
  }
  rx_late_run_ = 0;
  stats_.lost_packets += ahead - 1u;
  rx_last_seq_ = seq;
}

// Validates datagram `next` of the batch; true when its frames may be decoded (cursor set).
bool CannelloniBus::open_packet() {
  Buffers& b = *buffers_;
  Buffers::RxSlot& s = b.rx[b.next];
  const msghdr& h = b.rx_msgs[b.next].msg_hdr;
  const std::size_t size = b.rx_msgs[b.next].msg_len;

  // Control messages first: the drop counter is the socket's, whoever sent the datagram.
  const scm_timestamping* stamps = nullptr;
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&h), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPING) {
      stamps = reinterpret_cast<const scm_timestamping*>(CMSG_DATA(c));
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      stats_.kernel_drops = drops;  // cumulative per socket
    }
  }
  if (h.msg_namelen < sizeof(sockaddr_in) || s.from.sin_family != AF_INET ||
      s.from.sin_addr.s_addr != b.remote.sin_addr.s_addr || s.from.sin_port != b.remote.sin_port) {
    ++stats_.foreign_source;
    return false;
  }
  if ((h.msg_flags & MSG_TRUNC) != 0) {
    refuse(refusals_.oversized);
    return false;
  }
  const std::uint8_t* p = s.data.data();
  if (size < cannelloni::kHeaderBytes) {
    refuse(refusals_.too_short);
    return false;
  }
  if (p[0] != cannelloni::kVersion) {
    refuse(refusals_.bad_version);
    return false;
  }
  if (p[1] != cannelloni::kOpData) {
    refuse(refusals_.bad_op_code);
    return false;
  }
  // The header is cannelloni's: its sequence number counts even if the body turns out bad, so
  // lost_packets means datagrams that never arrived.
  track_sequence(p[2]);
  const std::size_t count = (std::size_t{p[3]} << 8) | p[4];
  std::size_t pos = cannelloni::kHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t next = pos;
    switch (check_frame(p, size, pos, next)) {
      case FrameCheck::kOk:
        break;
      case FrameCheck::kTruncated:
        refuse(refusals_.truncated);
        return false;
      case FrameCheck::kBadLength:
        refuse(refusals_.bad_length);
        return false;
      case FrameCheck::kBadFrame:
        refuse(refusals_.bad_frame);
        return false;
    }
    pos = next;
  }
  if (pos != size) {
    refuse(refusals_.trailing_bytes);
    return false;
  }
  ++stats_.rx_packets;
  TimeNs t = b.batch_mono;
  if (options_.timestamps == TimestampSource::kSoftware && stamps != nullptr) {
    const TimeNs sw = to_ns(stamps->ts[0]);
    if (sw != 0) t = sw - b.clock_offset.offset();  // realtime - (realtime_now - monotonic_now)
  }
  b.packet_time = b.order.place(t, b.batch_mono);
  b.cursor = cannelloni::kHeaderBytes;
  b.frames_left = count;
  b.open = true;
  return true;
}

std::size_t CannelloniBus::drain(std::span<CanFrame> out) {
  Buffers& b = *buffers_;
  std::size_t total = 0;
  bool socket_empty = false;
  while (total < out.size()) {
    if (b.next >= b.count) {
      if (socket_empty) break;
      const std::size_t want = std::min(kBatch, out.size() - total);
      for (std::size_t i = 0; i < want; ++i) {
        Buffers::RxSlot& s = b.rx[i];
        s.iov.iov_base = s.data.data();
        s.iov.iov_len = s.data.size();
        msghdr& h = b.rx_msgs[i].msg_hdr;
        h = msghdr{};
        h.msg_name = &s.from;
        h.msg_namelen = sizeof s.from;
        h.msg_iov = &s.iov;
        h.msg_iovlen = 1;
        h.msg_control = s.control.data();
        h.msg_controllen = s.control.size();
      }
      const int n =
          recvmmsg(fd_, b.rx_msgs.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
      if (n <= 0) {
        const int err = errno;
        if (n < 0 && err != EAGAIN && err != EWOULDBLOCK && err != EINTR) {
          if (err == ENETDOWN) {
            ++stats_.interface_down;
            state_ = BusState::kDown;
          } else {
            ++stats_.read_errors;
          }
        }
        b.count = b.next = 0;
        break;
      }
      ++stats_.drains;
      b.count = static_cast<std::size_t>(n);
      b.next = 0;
      b.open = false;
      b.batch_mono = b.clock_offset.measure();
      if (b.count < want) socket_empty = true;
    }
    if (!b.open && !open_packet()) {
      ++b.next;
      continue;
    }
    const std::uint8_t* p = b.rx[b.next].data.data();
    while (b.frames_left > 0 && total < out.size()) {
      const std::uint32_t id = read_be32(p + b.cursor);
      const std::uint8_t len_byte = p[b.cursor + 4];
      b.cursor += cannelloni::kFrameBaseBytes;
      CanFrame f{};
      f.fd = (len_byte & cannelloni::kFdLengthFlag) != 0;
      f.len = static_cast<std::uint8_t>(len_byte & ~cannelloni::kFdLengthFlag);
      if (f.fd) f.bitrate_switch = (p[b.cursor++] & CANFD_BRS) != 0;
      const bool rtr = (id & CAN_RTR_FLAG) != 0;
      if (!rtr) {
        std::memcpy(f.data.data(), p + b.cursor, f.len);
        b.cursor += f.len;
      }
      --b.frames_left;
      f.error = (id & CAN_ERR_FLAG) != 0;
      f.extended = (id & CAN_EFF_FLAG) != 0;
      f.remote = !f.fd && rtr;
      f.id = f.error ? (id & CAN_ERR_MASK) : (f.extended ? id & CAN_EFF_MASK : id & CAN_SFF_MASK);
      f.rx_time_ns = b.packet_time;
      if (f.error) {
        if (!options_.error_frames) {
          ++stats_.frames_filtered;
          continue;
        }
        ++stats_.rx_error_frames;
        detail::apply_error_frame(f, state_, stats_);
      } else {
        // What CAN_RAW_FILTER does in the kernel for SocketCanBus: with filters, the frame format
        // must match and remote frames are refused.
        if ((f.fd && !options_.fd) ||
            (!options_.filters.empty() && (f.remote || !matches_any(options_.filters, f)))) {
          ++stats_.frames_filtered;
          continue;
        }
        ++stats_.rx_frames;
        if (f.fd) ++stats_.rx_fd_frames;
        stats_.last_rx_ns = f.rx_time_ns;
        detail::apply_traffic(state_, stats_);
      }
      out[total++] = f;
    }
    if (b.frames_left == 0) {
      b.open = false;
      ++b.next;
    }
  }
  return total;
}

std::size_t CannelloniBus::encode(const CanFrame& frame, std::uint8_t seq, std::uint8_t* out) {
  out[0] = cannelloni::kVersion;
  out[1] = cannelloni::kOpData;
  out[2] = seq;
  out[3] = 0;  // count = 1, big-endian
  out[4] = 1;
  std::uint32_t id = 0;
  if (frame.error) {
    id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else {
    id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
    if (frame.remote && !frame.fd) id |= CAN_RTR_FLAG;
  }
  write_be32(out + 5, id);
  std::size_t pos = cannelloni::kHeaderBytes + 4;
  const bool fd = frame.fd && !frame.error;
  const std::size_t len = fd ? fd_length_at_least(std::min<std::size_t>(frame.len, kCanFdMaxData))
                             : std::min<std::size_t>(frame.len, kCanMaxData);
  out[pos++] = static_cast<std::uint8_t>(len | (fd ? cannelloni::kFdLengthFlag : 0u));
  if (fd) out[pos++] = frame.bitrate_switch ? static_cast<std::uint8_t>(CANFD_BRS) : 0;
  if ((id & CAN_RTR_FLAG) == 0) {
    const std::size_t copy = std::min<std::size_t>(frame.len, len);
    std::memcpy(out + pos, frame.data.data(), copy);
    std::memset(out + pos + copy, 0, len - copy);  // FD padding up to the valid length
    pos += len;
  }
  return pos;
}

bool CannelloniBus::send(const CanFrame& frame) {
  if (frame.fd && !options_.fd) {
    ++stats_.tx_errors;
    return false;
  }
  Buffers& b = *buffers_;
  std::uint8_t* packet = b.tx[0].data();
  const std::size_t size = encode(frame, tx_seq_, packet);
  const ssize_t n = sendto(fd_, packet, size, MSG_DONTWAIT,
                           reinterpret_cast<const sockaddr*>(&b.remote), sizeof b.remote);
  if (n == static_cast<ssize_t>(size)) {
    ++stats_.tx_frames;
    ++tx_seq_;  // only datagrams that left: the peer's lost_packets counts the network's losses
    return true;
  }
  const int err = errno;
  if (n < 0 && (err == ENOBUFS || err == EAGAIN || err == EWOULDBLOCK)) {
    ++stats_.tx_dropped;
  } else {
    ++stats_.tx_errors;
    if (n < 0 && err == ENETDOWN) state_ = BusState::kDown;
  }
  return false;
}

std::size_t CannelloniBus::send_batch(std::span<const CanFrame> frames) {
  Buffers& b = *buffers_;
  std::size_t sent = 0;
  std::size_t next = 0;     // the first frame not yet sent
  std::size_t checked = 0;  // frames before this one were already checked (FD refusals counted)
  while (next < frames.size()) {
    std::size_t n = 0;
    std::size_t scan = next;
    for (; scan < frames.size() && n < kBatch; ++scan) {
      const CanFrame& f = frames[scan];
      if (f.fd && !options_.fd) {
        if (scan >= checked) ++stats_.tx_errors;
        continue;
      }
      b.tx_iov[n].iov_base = b.tx[n].data();
      b.tx_iov[n].iov_len = encode(f, static_cast<std::uint8_t>(tx_seq_ + n), b.tx[n].data());
      msghdr& h = b.tx_msgs[n].msg_hdr;
      h = msghdr{};
      h.msg_name = &b.remote;
      h.msg_namelen = sizeof b.remote;
      h.msg_iov = &b.tx_iov[n];
      h.msg_iovlen = 1;
      b.tx_frame[n] = scan;
      ++n;
    }
    checked = std::max(checked, scan);
    if (n == 0) break;
    const int done = sendmmsg(fd_, b.tx_msgs.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (done <= 0) {
      const int err = errno;
      // This batch and every later frame are lost.
      std::uint64_t rest = n;
      for (std::size_t i = scan; i < frames.size(); ++i) {
        if (frames[i].fd && !options_.fd) {
          ++stats_.tx_errors;
        } else {
          ++rest;
        }
      }
      if (err == ENOBUFS || err == EAGAIN || err == EWOULDBLOCK) {
        stats_.tx_dropped += rest;
      } else {
        stats_.tx_errors += rest;
        if (err == ENETDOWN) state_ = BusState::kDown;
      }
      return sent;
    }
    const auto ok = static_cast<std::size_t>(done);
    stats_.tx_frames += ok;
    tx_seq_ = static_cast<std::uint8_t>(tx_seq_ + ok);
    sent += ok;
    next = ok < n ? b.tx_frame[ok] : scan;
  }
  return sent;
}

}  // namespace legato::drivers
