// CannelloniBus over loopback UDP (label unit: needs no CAN in the kernel). Two buses back to back
// exchange 10 000 frames; a raw UDP socket checks the bytes sent against the cannelloni layout
// written out by hand here, and feeds hand-made, foreign, malformed and out-of-sequence datagrams.
// This binary replaces operator new to check that drain() and send() never allocate.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "legato/drivers/bus_factory.hpp"
#include "legato/drivers/cannelloni_bus.hpp"

namespace {
std::atomic<std::uint64_t> g_news{0};
}  // namespace

// The array, nothrow and sized forms of libstdc++ forward to these two. Not inlined: GCC would
// otherwise pair the malloc inside new with the free inside delete and warn.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace legato::drivers {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A plain UDP socket: the other end of a bus in the tests (a gateway, or a stranger).
class RawUdp {
 public:
  explicit RawUdp(const char* address = "127.0.0.1", std::uint16_t port = 0) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    inet_pton(AF_INET, address, &a.sin_addr);
    if (fd_ < 0 || bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      ADD_FAILURE() << "cannot bind a UDP socket to " << address << ":" << port;
    }
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~RawUdp() {
    if (fd_ >= 0) close(fd_);
  }
  RawUdp(const RawUdp&) = delete;
  RawUdp& operator=(const RawUdp&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }
  void send_to(std::uint16_t port, const Bytes& bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    const ssize_t n =
        sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    EXPECT_EQ(n, static_cast<ssize_t>(bytes.size()));
  }
  std::optional<Bytes> receive(int timeout_ms = 1000) const {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    Bytes b(70000);
    const ssize_t n = recv(fd_, b.data(), b.size(), 0);
    if (n < 0) return std::nullopt;
    b.resize(static_cast<std::size_t>(n));
    return b;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

/// Two free loopback ports (bound once by the kernel's choice, then released).
std::array<std::uint16_t, 2> free_ports() {
  RawUdp a;
  RawUdp b;
  return {a.port(), b.port()};
}

CannelloniOptions options(std::uint16_t local, std::uint16_t remote, bool fd = true) {
  CannelloniOptions o;
  o.local = {"127.0.0.1", local};
  o.remote = {"127.0.0.1", remote};
  o.fd = fd;
  return o;
}

// A cannelloni data packet written out by hand (big-endian everywhere).
struct Packet {
  Bytes b;
  explicit Packet(std::uint8_t seq, std::uint16_t count, std::uint8_t version = 2,
                  std::uint8_t op = 0)
      : b{version, op, seq, static_cast<std::uint8_t>(count >> 8),
          static_cast<std::uint8_t>(count)} {}
  /// `id` with its Linux flag bits; `len_byte` with 0x80 for FD (then `flags` follows).
  Packet& frame(std::uint32_t id, std::uint8_t len_byte, const Bytes& data,
                std::uint8_t flags = 0) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(id >> s));
    b.push_back(len_byte);
    if (len_byte & 0x80) b.push_back(flags);
    b.insert(b.end(), data.begin(), data.end());
    return *this;
  }
};

Bytes counting(std::size_t n, std::uint8_t start = 1) {
  Bytes d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<std::uint8_t>(start + i);
  return d;
}

std::vector<CanFrame> receive(CanBus& bus, std::size_t want, int timeout_ms = 2000,
                              std::size_t chunk = 256) {
  std::vector<CanFrame> got;
  std::vector<CanFrame> buf(chunk);
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got.size() < want && std::chrono::steady_clock::now() < end) {
    pollfd p{bus.fd(), POLLIN, 0};
    poll(&p, 1, 5);
    for (;;) {
      const std::size_t n = bus.drain(buf);
      got.insert(got.end(), buf.begin(), buf.begin() + static_cast<long>(n));
      if (n < buf.size()) break;
    }
  }
  return got;
}

/// Drains until nothing more arrives for `quiet_ms`.
std::vector<CanFrame> receive_all(CanBus& bus, int quiet_ms = 50) {
  std::vector<CanFrame> got;
  std::array<CanFrame, 64> buf{};
  for (;;) {
    pollfd p{bus.fd(), POLLIN, 0};
    if (poll(&p, 1, quiet_ms) <= 0) break;
    const std::size_t n = bus.drain(buf);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  }
  return got;
}

CanFrame data_frame(std::uint32_t id, const Bytes& data, bool extended = false, bool fd = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.fd = fd;
  f.len = static_cast<std::uint8_t>(data.size());
  std::copy(data.begin(), data.end(), f.data.begin());
  return f;
}

CanFrame error_frame(std::uint32_t cls, std::uint8_t ctrl = 0) {
  CanFrame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  f.data[1] = ctrl;
  return f;
}

constexpr std::array<std::uint8_t, 7> kFdLengths = {12, 16, 20, 24, 32, 48, 64};

/// Frame i of the round trip: classic, FD (BRS on every other), extended, remote, error frames.
CanFrame mixed_frame(std::uint32_t i) {
  CanFrame f;
  switch (i % 5) {
    case 0:  // classic 11-bit, 0..8 bytes
      f.id = 0x100 + (i % 0x600);
      f.len = static_cast<std::uint8_t>(i % 9);
      break;
    case 1:  // FD 11-bit, the valid lengths above 8
      f.id = 0x010;
      f.fd = true;
      f.bitrate_switch = (i / 5) % 2 == 0;
      f.len = kFdLengths[(i / 5) % kFdLengths.size()];
      break;
    case 2:  // classic 29-bit
      f.id = 0x1234000 + i;
      f.extended = true;
      f.len = 8;
      break;
    case 3:  // FD 29-bit, short
      f.id = 0x18FF0000 | (i & 0xFFFF);
      f.extended = true;
      f.fd = true;
      f.len = static_cast<std::uint8_t>(i % 9);
      break;
    default:
      if (i % 50 == 4) {  // an error frame: a protocol error (no state change)
        f = error_frame(CAN_ERR_PROT, 0);
        f.data[2] = CAN_ERR_PROT_BIT;
        f.data[6] = static_cast<std::uint8_t>(i);
        return f;
      }
      if (i % 50 == 9) {  // a remote request for 4 bytes
        f.id = 0x7FF;
        f.remote = true;
        f.len = 4;
        return f;
      }
      f.id = 0x7FF;
      f.len = 1;
      break;
  }
  for (std::size_t k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(i * 7 + k);
  return f;
}

void expect_same(const CanFrame& got, const CanFrame& want, std::uint32_t i) {
  ASSERT_EQ(got.id, want.id) << "frame " << i;
  EXPECT_EQ(got.extended, want.extended) << "frame " << i;
  EXPECT_EQ(got.fd, want.fd) << "frame " << i;
  EXPECT_EQ(got.bitrate_switch, want.bitrate_switch) << "frame " << i;
  EXPECT_EQ(got.error, want.error) << "frame " << i;
  EXPECT_EQ(got.remote, want.remote) << "frame " << i;
  ASSERT_EQ(got.len, want.len) << "frame " << i;
  if (!want.remote) {
    for (std::size_t k = 0; k < want.len; ++k) {
      ASSERT_EQ(got.data[k], want.data[k]) << "frame " << i << " byte " << k;
    }
  }
}

TEST(CannelloniBus, TenThousandFramesRoundTripInOrderWithTimestamps) {
  const auto [pa, pb] = free_ports();
  CannelloniBus a(options(pa, pb));
  CannelloniBus b(options(pb, pa));
  for (const std::string& w : b.warnings()) {
    if (w.find("SO_TIMESTAMPING refused") != std::string::npos) {
      GTEST_SKIP() << "this kernel (or emulator, e.g. qemu-user) has no SO_TIMESTAMPING: " << w;
    }
  }
  EXPECT_EQ(a.interface(), "cannelloni:127.0.0.1:" + std::to_string(pa));
  EXPECT_EQ(a.local_port(), pa);

  constexpr std::uint32_t kN = 10'000;
  std::vector<CanFrame> sent;
  std::vector<CanFrame> got;
  const TimeNs t0 = monotonic_now_ns();
  for (std::uint32_t i = 0; i < kN;) {
    // 100 at a time (alternately frame by frame and as one batch), then read them: the socket
    // queue never overflows.
    std::vector<CanFrame> chunk;
    for (std::uint32_t k = 0; k < 100 && i < kN; ++k, ++i) chunk.push_back(mixed_frame(i));
    if ((i / 100) % 2 == 0) {
      for (const CanFrame& f : chunk) ASSERT_TRUE(a.send(f));
    } else {
      ASSERT_EQ(a.send_batch(chunk), chunk.size());
    }
    sent.insert(sent.end(), chunk.begin(), chunk.end());
    const std::vector<CanFrame> r = receive(b, chunk.size());
    got.insert(got.end(), r.begin(), r.end());
    ASSERT_EQ(got.size(), sent.size()) << "after " << i << " frames";
  }
  const TimeNs t1 = monotonic_now_ns();

  std::uint64_t fd = 0;
  std::uint64_t errors = 0;
  TimeNs last = 0;
  // Stamps go forward, except where the bus refines its REALTIME - MONOTONIC offset: a first
  // estimate measured across a preemption (a loaded host: seen once in CI, 0.44 ms) is replaced
  // by a tighter one, which moves later stamps back by up to the first one's read gap.
  int refinements = 0;
  for (std::uint32_t i = 0; i < kN; ++i) {
    expect_same(got[i], sent[i], i);
    if (sent[i].fd) ++fd;
    if (sent[i].error) ++errors;
    ASSERT_GE(got[i].rx_time_ns, t0) << i;
    ASSERT_LE(got[i].rx_time_ns, t1) << i;
    if (got[i].rx_time_ns < last) {
      ++refinements;
      ASSERT_LT(last - got[i].rx_time_ns, 2'000'000) << i;
    }
    last = got[i].rx_time_ns;
  }
  EXPECT_LE(refinements, 3);
  EXPECT_GT(errors, 0u);
  const BusStatistics& s = b.statistics();
  EXPECT_EQ(s.rx_frames, kN - errors);
  EXPECT_EQ(s.rx_fd_frames, fd);
  EXPECT_EQ(s.rx_error_frames, errors);
  EXPECT_EQ(s.protocol_errors, errors);
  EXPECT_EQ(s.rx_packets, kN);  // one frame per datagram
  EXPECT_EQ(s.packets_refused, 0u);
  EXPECT_EQ(s.lost_packets, 0u);  // the sequence number wrapped 39 times
  EXPECT_EQ(s.reordered_packets, 0u);
  EXPECT_EQ(s.kernel_drops, 0u);
  EXPECT_EQ(s.foreign_source, 0u);
  EXPECT_EQ(a.statistics().tx_frames, kN);
  EXPECT_EQ(a.statistics().tx_dropped + a.statistics().tx_errors, 0u);
  EXPECT_EQ(b.state(), BusState::kActive);
}

TEST(CannelloniBus, TimestampIsTheKernelsReceiveTimeNotTheDrainTime) {
  const auto [pa, pb] = free_ports();
  CannelloniBus a(options(pa, pb));
  CannelloniBus b(options(pb, pa));
  for (const std::string& w : b.warnings()) {
    if (w.find("SO_TIMESTAMPING refused") != std::string::npos) {
      GTEST_SKIP() << "this kernel (or emulator, e.g. qemu-user) has no SO_TIMESTAMPING: " << w;
    }
  }
  const TimeNs before = monotonic_now_ns();
  ASSERT_TRUE(a.send(data_frame(0x55, {1, 2})));
  const TimeNs after = monotonic_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const TimeNs drained = monotonic_now_ns();
  const std::vector<CanFrame> got = receive(b, 1);
  ASSERT_EQ(got.size(), 1u);
  // Loopback delivers during the sendto call or just after it; the drain came 30 ms later.
  EXPECT_GE(got[0].rx_time_ns, before);
  EXPECT_LT(got[0].rx_time_ns, drained - 20'000'000);
  EXPECT_LT(after, drained - 20'000'000);
}

TEST(CannelloniBus, WithoutTimestampsFramesGetTheDrainTime) {
  const auto [pa, pb] = free_ports();
  CannelloniOptions ob = options(pb, pa);
  ob.timestamps = TimestampSource::kNone;
  CannelloniBus a(options(pa, pb));
  CannelloniBus b(ob);
  ASSERT_TRUE(a.send(data_frame(0x56, {3})));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const TimeNs before_drain = monotonic_now_ns();
  const std::vector<CanFrame> got = receive(b, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GE(got[0].rx_time_ns, before_drain);
}

TEST(CannelloniBus, SentBytesAreTheCannelloniLayout) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  std::vector<Bytes> want;

  ASSERT_TRUE(bus.send(data_frame(0x123, {0xAA, 0xBB, 0xCC})));
  want.push_back(Packet(0, 1).frame(0x123, 3, {0xAA, 0xBB, 0xCC}).b);

  CanFrame fd = data_frame(0x1ABCDE, counting(12), true, true);
  fd.bitrate_switch = true;
  ASSERT_TRUE(bus.send(fd));
  want.push_back(Packet(1, 1).frame(0x1ABCDE | CAN_EFF_FLAG, 0x80 | 12, counting(12), 0x01).b);

  CanFrame rtr = data_frame(0x7E5, {});
  rtr.remote = true;
  rtr.len = 6;  // the DLC asked for: no data bytes on the wire
  ASSERT_TRUE(bus.send(rtr));
  want.push_back(Packet(2, 1).frame(0x7E5 | CAN_RTR_FLAG, 6, {}).b);

  CanFrame err = error_frame(CAN_ERR_BUSOFF);
  ASSERT_TRUE(bus.send(err));
  want.push_back(Packet(3, 1).frame(CAN_ERR_BUSOFF | CAN_ERR_FLAG, 8, Bytes(8, 0)).b);

  // 13 bytes is no CAN FD length: padded with zeros to 16, as a controller would.
  ASSERT_TRUE(bus.send(data_frame(0x20, counting(13), false, true)));
  Bytes padded = counting(13);
  padded.resize(16, 0);
  want.push_back(Packet(4, 1).frame(0x20, 0x80 | 16, padded, 0x00).b);

  // A classic frame never carries more than 8 bytes.
  CanFrame long_classic = data_frame(0x21, counting(8));
  long_classic.len = 12;
  ASSERT_TRUE(bus.send(long_classic));
  want.push_back(Packet(5, 1).frame(0x21, 8, counting(8)).b);

  // send_batch: one datagram per frame, numbering continues.
  const std::vector<CanFrame> batch = {data_frame(0x30, {1}), data_frame(0x31, {2})};
  ASSERT_EQ(bus.send_batch(batch), 2u);
  want.push_back(Packet(6, 1).frame(0x30, 1, {1}).b);
  want.push_back(Packet(7, 1).frame(0x31, 1, {2}).b);

  for (std::size_t i = 0; i < want.size(); ++i) {
    const std::optional<Bytes> got = gateway.receive();
    ASSERT_TRUE(got.has_value()) << "datagram " << i;
    EXPECT_EQ(*got, want[i]) << "datagram " << i;
  }
  EXPECT_EQ(bus.statistics().tx_frames, want.size());

  // An FD frame on a bus without FD is refused and counted, nothing is sent.
  CannelloniBus classic_bus(options(0, gateway.port(), false));
  EXPECT_FALSE(classic_bus.send(fd));
  EXPECT_EQ(classic_bus.send_batch(std::vector<CanFrame>{fd, data_frame(0x40, {9})}), 1u);
  EXPECT_EQ(classic_bus.statistics().tx_errors, 2u);
  const std::optional<Bytes> only = gateway.receive();
  ASSERT_TRUE(only.has_value());
  EXPECT_EQ(*only, Packet(0, 1).frame(0x40, 1, {9}).b);
  EXPECT_FALSE(gateway.receive(50).has_value());
}

TEST(CannelloniBus, HandMadeMultiFramePacketDecodes) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  Packet p(7, 4);
  p.frame(0x0AB, 2, {0x11, 0x22})
      .frame(0x1FFFFFFF | CAN_EFF_FLAG, 0x80 | 64, counting(64, 100), 0x01)
      .frame(0x100 | CAN_RTR_FLAG, 8, {})
      .frame(0x042, 0x80 | 0, {}, 0x00);
  gateway.send_to(bus.local_port(), p.b);
  const std::vector<CanFrame> got = receive(bus, 4);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].id, 0x0ABu);
  EXPECT_FALSE(got[0].extended || got[0].fd || got[0].remote || got[0].error);
  EXPECT_EQ(got[0].len, 2);
  EXPECT_EQ(got[0].data[1], 0x22);
  EXPECT_EQ(got[1].id, 0x1FFFFFFFu);
  EXPECT_TRUE(got[1].extended && got[1].fd && got[1].bitrate_switch);
  EXPECT_EQ(got[1].len, 64);
  EXPECT_EQ(got[1].data[0], 100);
  EXPECT_EQ(got[1].data[63], 163);
  EXPECT_EQ(got[2].id, 0x100u);
  EXPECT_TRUE(got[2].remote);
  EXPECT_EQ(got[2].len, 8);
  EXPECT_EQ(got[2].data[0], 0);
  EXPECT_TRUE(got[3].fd);
  EXPECT_FALSE(got[3].bitrate_switch);
  EXPECT_EQ(got[3].len, 0);
  // One datagram, one receive time.
  for (const CanFrame& f : got) EXPECT_EQ(f.rx_time_ns, got[0].rx_time_ns);
  EXPECT_EQ(bus.statistics().rx_packets, 1u);
  EXPECT_EQ(bus.statistics().rx_frames, 4u);
  EXPECT_EQ(bus.statistics().rx_fd_frames, 2u);
  EXPECT_EQ(bus.statistics().packets_refused, 0u);
}

TEST(CannelloniBus, ADatagramLargerThanTheOutputIsKeptForTheNextDrain) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  Packet big(0, 200);
  for (std::uint32_t i = 0; i < 200; ++i) big.frame(i, 1, {static_cast<std::uint8_t>(i)});
  gateway.send_to(bus.local_port(), big.b);
  gateway.send_to(bus.local_port(), Packet(1, 1).frame(0x300, 1, {0xEE}).b);
  // Read 3 frames at a time: all 201 come, in order.
  const std::vector<CanFrame> got = receive(bus, 201, 2000, 3);
  ASSERT_EQ(got.size(), 201u);
  for (std::uint32_t i = 0; i < 200; ++i) {
    ASSERT_EQ(got[i].id, i);
    ASSERT_EQ(got[i].data[0], static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(got[200].id, 0x300u);
  EXPECT_EQ(bus.statistics().rx_packets, 2u);
  std::array<CanFrame, 4> none{};
  EXPECT_EQ(bus.drain(none), 0u);
  EXPECT_EQ(bus.drain(std::span<CanFrame>{}), 0u);
}

TEST(CannelloniBus, FiltersAreAppliedInUserSpaceAndCounted) {
  RawUdp gateway;
  CannelloniOptions o = options(0, gateway.port(), false);
  o.filters = {exact_filter(0x123, false), CanFilter{0x18FF0000, 0x1FFF0000, true}};
  CannelloniBus bus(o);
  Packet p(0, 8);
  p.frame(0x123, 1, {1})                                   // taken
      .frame(0x124, 1, {2})                                // other id
      .frame(0x123 | CAN_EFF_FLAG, 1, {3})                 // right number, 29-bit: other format
      .frame(0x18FF1234 | CAN_EFF_FLAG, 1, {4})            // taken (mask)
      .frame(0x123 | CAN_RTR_FLAG, 1, {})                  // remote frames do not pass filters
      .frame(CAN_ERR_FLAG | CAN_ERR_PROT, 8, Bytes(8, 0))  // error frames bypass id filters
      .frame(0x123, 0x80 | 12, counting(12))               // FD on a non-FD bus
      .frame(0x17FF1234 | CAN_EFF_FLAG, 1, {5});           // outside the mask
  gateway.send_to(bus.local_port(), p.b);
  const std::vector<CanFrame> got = receive(bus, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].id, 0x123u);
  EXPECT_FALSE(got[0].extended);
  EXPECT_EQ(got[1].id, 0x18FF1234u);
  EXPECT_TRUE(got[2].error);
  EXPECT_EQ(bus.statistics().frames_filtered, 5u);
  EXPECT_EQ(bus.statistics().rx_frames, 2u);
  EXPECT_EQ(bus.statistics().rx_error_frames, 1u);

  // error_frames off: error frames are dropped too and leave the state alone.
  CannelloniOptions quiet = options(0, gateway.port());
  quiet.error_frames = false;
  CannelloniBus q(quiet);
  gateway.send_to(
      q.local_port(),
      Packet(0, 2).frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8, Bytes(8, 0)).frame(0x10, 1, {1}).b);
  const std::vector<CanFrame> qgot = receive(q, 1);
  ASSERT_EQ(qgot.size(), 1u);
  EXPECT_EQ(qgot[0].id, 0x10u);
  EXPECT_EQ(q.statistics().frames_filtered, 1u);
  EXPECT_EQ(q.statistics().bus_off, 0u);
  EXPECT_EQ(q.state(), BusState::kActive);
}

TEST(CannelloniBus, OnlyTheRemoteAddressAndPortAreTaken) {
  RawUdp gateway;
  RawUdp stranger;                               // same host, another port
  RawUdp impostor("127.0.0.2", gateway.port());  // another address, the gateway's port
  CannelloniBus bus(options(0, gateway.port()));
  const Bytes good = Packet(0, 1).frame(0x10, 1, {1}).b;
  stranger.send_to(bus.local_port(), good);
  impostor.send_to(bus.local_port(), good);
  gateway.send_to(bus.local_port(), Packet(1, 1).frame(0x11, 1, {2}).b);
  const std::vector<CanFrame> got = receive(bus, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x11u);
  EXPECT_TRUE(receive_all(bus).empty());
  EXPECT_EQ(bus.statistics().foreign_source, 2u);
  EXPECT_EQ(bus.statistics().rx_packets, 1u);
  EXPECT_EQ(bus.statistics().packets_refused, 0u);
  EXPECT_EQ(bus.statistics().lost_packets, 0u);  // foreign numbering is not ours
}

TEST(CannelloniBus, MalformedDatagramsAreRefusedCountedAndTheNextGoodOneDecodes) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  const std::uint16_t port = bus.local_port();
  // Sequence numbers run on across datagrams whose header is cannelloni's (version 2, DATA), so
  // that no loss is seen; the others carry no sequence the bus trusts.
  std::uint8_t seq = 0;
  gateway.send_to(port, {2, 0, 0});                                        // too short
  gateway.send_to(port, Packet(seq, 1, 1).frame(0x10, 1, {1}).b);          // version 1
  gateway.send_to(port, Packet(seq, 1, 3).frame(0x10, 1, {1}).b);          // version 3
  gateway.send_to(port, Packet(seq, 0, 2, 1).b);                           // ACK op code
  gateway.send_to(port, Packet(seq++, 2).frame(0x10, 1, {1}).b);           // count 2, one frame
  gateway.send_to(port, Packet(seq++, 1).frame(0x10, 8, {1, 2, 3, 4}).b);  // data cut short
  Packet cut_header(seq++, 1);
  cut_header.b.insert(cut_header.b.end(), {0, 0, 1});  // 3 of the 5 frame header bytes
  gateway.send_to(port, cut_header.b);
  Packet cut_flags(seq++, 1);
  cut_flags.b.insert(cut_flags.b.end(), {0, 0, 0, 0x10, 0x80 | 8});  // FD without its flags byte
  gateway.send_to(port, cut_flags.b);
  gateway.send_to(port, Packet(seq++, 0xFFFF).frame(0x10, 1, {1}).b);     // count far too large
  gateway.send_to(port, Packet(seq++, 1).frame(0x10, 9, counting(9)).b);  // classic length 9
  gateway.send_to(port, Packet(seq++, 1).frame(0x10, 15, counting(15)).b);
  gateway.send_to(port, Packet(seq++, 1).frame(0x10, 0x80 | 13, counting(13)).b);      // FD 13
  gateway.send_to(port, Packet(seq++, 1).frame(0x10, 0x80 | 65, counting(65)).b);      // FD 65
  gateway.send_to(port, Packet(seq++, 1).frame(0x10 | CAN_RTR_FLAG, 0x80 | 8, {}).b);  // FD RTR
  gateway.send_to(port, Packet(seq++, 1).frame(CAN_ERR_FLAG | 0x40, 0x80 | 8, Bytes(8, 0)).b);
  Packet trailing(seq++, 1);
  trailing.frame(0x10, 1, {1});
  trailing.b.push_back(0);
  gateway.send_to(port, trailing.b);  // one byte more than the frames
  Packet huge(seq, 1);
  huge.frame(0x10, 1, {1});
  huge.b.resize(CannelloniBus::kMaxPacketBytes + 100, 0);
  gateway.send_to(port, huge.b);  // oversized: dropped before its header is read
  gateway.send_to(port, Packet(seq++, 1).frame(0x321, 2, {0xAB, 0xCD}).b);  // good

  const std::vector<CanFrame> got = receive(bus, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x321u);
  EXPECT_EQ(got[0].len, 2);
  EXPECT_EQ(got[0].data[0], 0xAB);
  EXPECT_EQ(got[0].data[1], 0xCD);
  EXPECT_TRUE(receive_all(bus).empty());

  const CannelloniRefusals& r = bus.refusals();
  EXPECT_EQ(r.too_short, 1u);
  EXPECT_EQ(r.bad_version, 2u);
  EXPECT_EQ(r.bad_op_code, 1u);
  EXPECT_EQ(r.truncated, 5u);
  EXPECT_EQ(r.bad_length, 4u);
  EXPECT_EQ(r.bad_frame, 2u);
  EXPECT_EQ(r.trailing_bytes, 1u);
  EXPECT_EQ(r.oversized, 1u);
  const BusStatistics& s = bus.statistics();
  EXPECT_EQ(s.packets_refused, 17u);
  EXPECT_EQ(s.rx_packets, 1u);
  EXPECT_EQ(s.rx_frames, 1u);
  EXPECT_EQ(s.lost_packets, 0u);
  EXPECT_EQ(s.reordered_packets, 0u);
}

TEST(CannelloniBus, RandomDatagramsNeverCrashAndAreEachTakenOrRefused) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 120);
  constexpr int kN = 3000;
  std::size_t frames = 0;
  for (int k = 0; k < kN; ++k) {
    Bytes d(static_cast<std::size_t>(length(rng)));
    for (std::uint8_t& x : d) x = static_cast<std::uint8_t>(byte(rng));
    if (d.size() >= 5 && k % 2 == 0) {  // half of them with a valid header and a small count
      d[0] = 2;
      d[1] = 0;
      d[3] = 0;
      d[4] = static_cast<std::uint8_t>(k % 4);
    }
    gateway.send_to(bus.local_port(), d);
    if (k % 50 == 49) frames += receive_all(bus, 5).size();
  }
  frames += receive_all(bus).size();
  gateway.send_to(bus.local_port(), Packet(0, 1).frame(0x5A5, 1, {0x5A}).b);
  const std::vector<CanFrame> last = receive(bus, 1);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].id, 0x5A5u);
  const BusStatistics& s = bus.statistics();
  EXPECT_EQ(s.rx_packets + s.packets_refused, static_cast<std::uint64_t>(kN) + 1);
  EXPECT_GT(s.packets_refused, static_cast<std::uint64_t>(kN) / 2);
  EXPECT_EQ(frames, s.rx_frames + s.rx_error_frames - 1);
  EXPECT_EQ(s.kernel_drops, 0u);
}

TEST(CannelloniBus, SequenceGapsAreCountedAsLostDatagrams) {
  RawUdp gateway;
  CannelloniBus bus(options(0, gateway.port()));
  auto send = [&](std::uint8_t seq) {
    gateway.send_to(bus.local_port(), Packet(seq, 1).frame(seq, 1, {seq}).b);
  };
  for (std::uint8_t seq : {10, 11, 14, 15}) send(seq);  // 12 and 13 lost
  EXPECT_EQ(receive(bus, 4).size(), 4u);
  EXPECT_EQ(bus.statistics().lost_packets, 2u);
  send(15);  // a duplicate: delivered, counted, not a loss
  send(16);
  EXPECT_EQ(receive(bus, 2).size(), 2u);
  EXPECT_EQ(bus.statistics().reordered_packets, 1u);
  EXPECT_EQ(bus.statistics().lost_packets, 2u);
  for (int seq = 17; seq <= 255; ++seq) send(static_cast<std::uint8_t>(seq));
  send(0);  // 255 -> 0 wraps without a loss
  send(2);  // 0 -> 2 across nothing: one lost
  EXPECT_EQ(receive(bus, 241, 3000).size(), 241u);
  EXPECT_EQ(bus.statistics().lost_packets, 3u);
  for (int seq = 3; seq <= 99; ++seq) send(static_cast<std::uint8_t>(seq));
  EXPECT_EQ(receive(bus, 97, 3000).size(), 97u);
  // The sender restarted at 0: three datagrams behind in a row are taken as the new numbering.
  send(0);
  send(1);
  send(2);
  send(3);
  EXPECT_EQ(receive(bus, 4).size(), 4u);
  EXPECT_EQ(bus.statistics().reordered_packets, 4u);
  EXPECT_EQ(bus.statistics().lost_packets, 3u);
}

TEST(CannelloniBus, ErrorFramesDriveTheBusStateAndTrafficRecoversIt) {
  const auto [pa, pb] = free_ports();
  CannelloniBus a(options(pa, pb));
  CannelloniBus b(options(pb, pa));
  ASSERT_TRUE(a.send(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)));
  ASSERT_EQ(receive(b, 1).size(), 1u);
  EXPECT_EQ(b.state(), BusState::kWarning);
  EXPECT_EQ(b.statistics().error_warning, 1u);
  ASSERT_TRUE(a.send(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)));
  ASSERT_EQ(receive(b, 1).size(), 1u);
  EXPECT_EQ(b.state(), BusState::kPassive);
  EXPECT_EQ(b.statistics().error_passive, 1u);

  ASSERT_TRUE(a.send(error_frame(CAN_ERR_BUSOFF)));
  const std::vector<CanFrame> off = receive(b, 1);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_TRUE(off[0].error);
  EXPECT_EQ(off[0].id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(b.state(), BusState::kBusOff);
  EXPECT_EQ(b.statistics().bus_off, 1u);
  // Passive while bus-off stays bus-off.
  ASSERT_TRUE(a.send(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)));
  ASSERT_EQ(receive(b, 1).size(), 1u);
  EXPECT_EQ(b.state(), BusState::kBusOff);

  ASSERT_TRUE(a.send(data_frame(0x10, {1})));
  ASSERT_EQ(receive(b, 1).size(), 1u);
  EXPECT_EQ(b.state(), BusState::kActive);
  EXPECT_EQ(b.statistics().restarts, 1u);
  EXPECT_EQ(b.statistics().rx_error_frames, 4u);
}

TEST(CannelloniBus, StartUpErrorsSayWhatIsWrong) {
  RawUdp taken;
  auto message = [](const CannelloniOptions& o) -> std::string {
    try {
      CannelloniBus bus(o);
    } catch (const BusError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string in_use = message(options(taken.port(), 20001));
  EXPECT_NE(
      in_use.find("UDP port " + std::to_string(taken.port()) + " on 127.0.0.1 is already in use"),
      std::string::npos)
      << in_use;
  EXPECT_NE(in_use.find("cannelloni:127.0.0.1:" + std::to_string(taken.port())), std::string::npos)
      << in_use;

  CannelloniOptions bad = options(0, 20001);
  bad.local.address = "127.0.0.1.5";
  EXPECT_EQ(message(bad),
            "cannelloni: local address '127.0.0.1.5' is not a dotted IPv4 address (like "
            "192.168.0.3) or localhost");
  bad = options(0, 20001);
  bad.remote.address = "gateway";
  EXPECT_NE(message(bad).find("remote address 'gateway' is not a dotted IPv4 address"),
            std::string::npos);
  bad = options(0, 20001);
  bad.remote.address = "0.0.0.0";
  EXPECT_NE(message(bad).find("the remote must be the gateway's unicast address"),
            std::string::npos);
  bad = options(0, 0);
  EXPECT_NE(message(bad).find("the remote port must be 1..65535"), std::string::npos);
  bad = options(0, 20001);
  bad.timestamps = TimestampSource::kHardware;
  EXPECT_NE(message(bad).find("hardware timestamps need a CAN controller"), std::string::npos);
  bad = options(20002, 20001);
  bad.local.address = "192.0.2.1";  // TEST-NET-1: on no host
  EXPECT_NE(message(bad).find("192.0.2.1 is not an address of this host"), std::string::npos)
      << message(bad);

  // "localhost" is 127.0.0.1.
  CannelloniOptions ok = options(0, 20001);
  ok.local.address = "localhost";
  CannelloniBus bus(ok);
  EXPECT_EQ(bus.options().local.address, "127.0.0.1");
  EXPECT_EQ(bus.interface(), "cannelloni:127.0.0.1:" + std::to_string(bus.local_port()));
}

TEST(CannelloniBus, OpenBusBuildsItFromTheConfig) {
  const auto [pa, pb] = free_ports();
  BusConfig c;
  c.name = "imu";
  c.transport = BusTransport::kCannelloni;
  c.local = {"127.0.0.1", pa};
  c.remote = {"127.0.0.1", pb};
  c.fd = true;
  const std::unique_ptr<CanBus> bus = open_bus(c, {exact_filter(0x10, false)});
  ASSERT_NE(dynamic_cast<CannelloniBus*>(bus.get()), nullptr);
  EXPECT_EQ(bus->interface(), "cannelloni:127.0.0.1:" + std::to_string(pa));
  const auto& o = dynamic_cast<CannelloniBus&>(*bus).options();
  EXPECT_TRUE(o.fd);
  ASSERT_EQ(o.filters.size(), 1u);
  EXPECT_EQ(o.remote, (UdpEndpoint{"127.0.0.1", pb}));
  CannelloniBus peer(options(pb, pa));
  ASSERT_TRUE(peer.send(data_frame(0x11, {1})));
  ASSERT_TRUE(peer.send(data_frame(0x10, {2})));
  const std::vector<CanFrame> got = receive(*bus, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x10u);
  EXPECT_EQ(bus->statistics().frames_filtered, 1u);
  // The default config is still HyQ on SocketCAN.
  for (const BusConfig& b : DriversConfig{}.buses) EXPECT_EQ(b.transport, BusTransport::kSocketcan);
}

TEST(CannelloniBus, DrainAndSendDoNotAllocate) {
  const auto [pa, pb] = free_ports();
  CannelloniOptions oa = options(pa, pb);
  oa.filters = {exact_filter(0x10, false), exact_filter(0x11, false)};
  CannelloniBus a(oa);
  CannelloniBus b(options(pb, pa));
  RawUdp gateway;
  RawUdp stranger;
  CannelloniBus c(options(0, gateway.port()));
  // Everything the loop sends is built before it.
  std::array<CanFrame, 5> singles = {data_frame(0x10, {1}), data_frame(0x11, {1}),
                                     data_frame(0x12, {1}), data_frame(0x13, {1}),
                                     error_frame(CAN_ERR_BUSOFF)};
  std::array<CanFrame, 8> batch{};
  for (CanFrame& f : batch) f = data_frame(0x10, {1, 2, 3});
  const CanFrame back = data_frame(0x20, {1});
  const Bytes truncated = Packet(0, 3).frame(0x10, 1, {1}).b;
  const Bytes good = Packet(1, 2).frame(0x10, 1, {1}).frame(0x11, 0x80 | 64, counting(64)).b;
  std::array<CanFrame, 64> buf{};
  std::array<CanFrame, 1> one{};

  const std::uint64_t before = g_news.load();
  std::size_t got_a = 0;
  std::size_t got_c = 0;
  for (int round = 0; round < 50; ++round) {
    for (const CanFrame& f : singles) (void)b.send(f);
    (void)b.send_batch(batch);
    (void)a.send(back);
    gateway.send_to(c.local_port(), truncated);
    stranger.send_to(c.local_port(), good);
    gateway.send_to(c.local_port(), good);
    const auto want_a = static_cast<std::size_t>(round + 1) * 11;
    const auto want_c = static_cast<std::size_t>(round + 1) * 2;
    for (int spin = 0; spin < 200 && (got_a < want_a || got_c < want_c); ++spin) {
      pollfd p[2] = {{a.fd(), POLLIN, 0}, {c.fd(), POLLIN, 0}};
      poll(p, 2, 5);
      got_a += a.drain(buf);
      got_c += c.drain(one);  // one frame at a time: the datagram is kept between calls
    }
  }
  const std::uint64_t during = g_news.load() - before;
  EXPECT_EQ(during, 0u) << "operator new called in send/drain";
  // a: 0x10, 0x11, the error frame and the batch of 8 (0x12 and 0x13 filtered).
  EXPECT_EQ(got_a, 50u * 11u);
  EXPECT_EQ(a.statistics().frames_filtered, 50u * 2u);
  EXPECT_EQ(got_c, 50u * 2u);
  EXPECT_EQ(c.statistics().packets_refused, 50u);
  EXPECT_EQ(c.statistics().foreign_source, 50u);
}

}  // namespace
}  // namespace legato::drivers
