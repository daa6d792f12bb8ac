// The perception link's cost to the RT thread.
//
// BM_TickComputeUnderFlood: the 1 kHz tick (estimator on a simulated trot, popping the correction
//   ring as the RT loop does) on CPU 1, paced by clock_nanosleep, while the link's receive thread
//   (CPU 0) takes a flood of 100 000 garbage datagrams per second on loopback from a flooder
//   thread (CPU 0): a third random bytes, a third well framed but signed with another key, a third
//   truncated. Quiet and flooded blocks of 500 ticks alternate, so that both distributions are
//   measured in the same run on this shared machine. Counters: p50 / p99 / p99.9 of the tick's
//   compute time in each condition (microseconds), the ratio of the p99.9s, and the refusal rate
//   the link achieved (the flood really arrived).
// BM_RingPushPop<T>: one push plus one pop of the RT rings' records (correction, state stream).
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <ctime>
#include <random>
#include <thread>
#include <vector>

#include "legato/common/spsc_ring.hpp"
#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/link/link_endpoint.hpp"
#include "legato/runtime/link_bridge.hpp"
#include "legato/runtime/rt_loop.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato {
namespace {

constexpr int kBlockTicks = 500;
constexpr int kBlocks = 24;  // 12 quiet + 12 flooded: 12 s, 6000 ticks each
constexpr int kFloodPerSecond = 100'000;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void pin_to_cpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  (void)pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

struct Sample {
  ImuSample imu;
  JointSample joints;
};

const std::vector<Sample>& trot() {
  static const std::vector<Sample> v = [] {
    sim::SimulatorSpec s;
    s.motion.start_position = Vec3(0, 0, sim::standing_height(hyq().robot, hyq().nominal_q));
    s.motion.stand_duration_s = 3.0;
    s.motion.forward_speed = 0.4;
    sim::RobotSimulator simulator(hyq().robot, hyq().nominal_q, s);
    std::vector<Sample> out;
    const int n = kBlocks * kBlockTicks + 3000;
    out.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const sim::SimSample& x = simulator.step();
      out.push_back({x.imu, x.joints});
    }
    return out;
  }();
  return v;
}

// Garbage datagrams of three kinds, made once.
std::vector<std::vector<std::uint8_t>> garbage() {
  std::vector<std::vector<std::uint8_t>> out;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  link::Key other{};
  other.fill(0x33);
  const link::Authenticator forger(wire::AuthAlgorithm::kBlake2b, other);
  for (int i = 0; i < 96; ++i) {
    std::vector<std::uint8_t> p;
    if (i % 3 == 0) {  // random bytes
      p.resize(static_cast<std::size_t>(40 + byte(rng)));
      for (auto& b : p) b = static_cast<std::uint8_t>(byte(rng));
    } else {  // framed, signed with another key; every other one cut short
      wire::Header h;
      h.auth = wire::AuthAlgorithm::kBlake2b;
      h.sequence = static_cast<std::uint64_t>(i);
      wire::AicpPose m;
      m.capture_ns = 1;
      for (int k = 0; k < 6; ++k)
        m.covariance[static_cast<std::size_t>(wire::covariance_index(k, k))] = 1.0;
      p.resize(wire::kMaxPacketSize);
      p.resize(wire::encode(h, wire::Message{m}, p));
      forger.sign(p);
      if (i % 3 == 2) p.resize(p.size() / 2);
    }
    out.push_back(std::move(p));
  }
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  return v[i];
}

class NullSink final : public link::LinkHandlers {
 public:
  explicit NullSink(runtime::CorrectionRing& ring) : ring_(ring) {}
  bool on_correction(const wire::Message& m) override {
    return ring_.push(runtime::to_correction(m));
  }

 private:
  runtime::CorrectionRing& ring_;
};

void BM_TickComputeUnderFlood(benchmark::State& state) {
  const std::vector<Sample>& walk = trot();
  auto ring = std::make_unique<runtime::CorrectionRing>();
  NullSink sink(*ring);
  link::LinkConfig cfg;
  cfg.bind_address = "127.0.0.1";
  cfg.bind_port = static_cast<std::uint16_t>(40000 + getpid() % 10000);
  cfg.peer_address = "127.0.0.1";
  cfg.peer_port = static_cast<std::uint16_t>(cfg.bind_port + 1);
  cfg.key_file = "(in memory)";
  link::Key key{};
  key.fill(0x11);
  pin_to_cpu(0);  // the link's threads inherit CPU 0
  link::LinkEndpoint endpoint(cfg, key, sink);
  std::string error;
  if (!endpoint.open(error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  endpoint.start();

  std::atomic<bool> flooding{false};
  std::atomic<bool> done{false};
  std::thread flooder([&] {
    pin_to_cpu(0);
    const auto packets = garbage();
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(cfg.bind_port);
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    constexpr int kBatch = 100;  // 100 per millisecond
    std::array<mmsghdr, kBatch> msgs{};
    std::array<iovec, kBatch> iov{};
    std::size_t next = 0;
    timespec wake{};
    clock_gettime(CLOCK_MONOTONIC, &wake);
    while (!done.load()) {
      wake.tv_nsec += 1'000'000'000 / (kFloodPerSecond / kBatch);
      if (wake.tv_nsec >= 1'000'000'000) {
        wake.tv_nsec -= 1'000'000'000;
        ++wake.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
      if (!flooding.load()) continue;
      for (int i = 0; i < kBatch; ++i) {
        const auto& p = packets[next++ % packets.size()];
        iov[static_cast<std::size_t>(i)] = {const_cast<std::uint8_t*>(p.data()), p.size()};
        msgs[static_cast<std::size_t>(i)] = mmsghdr{};
        msgs[static_cast<std::size_t>(i)].msg_hdr.msg_iov = &iov[static_cast<std::size_t>(i)];
        msgs[static_cast<std::size_t>(i)].msg_hdr.msg_iovlen = 1;
        msgs[static_cast<std::size_t>(i)].msg_hdr.msg_name = &to;
        msgs[static_cast<std::size_t>(i)].msg_hdr.msg_namelen = sizeof to;
      }
      (void)::sendmmsg(fd, msgs.data(), kBatch, 0);
    }
    ::close(fd);
  });

  pin_to_cpu(1);  // the "RT" thread, SCHED_FIFO 80 when allowed (as legato's)
  sched_param rt{};
  rt.sched_priority = 80;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &rt) == 0;
  Estimator est(hyq().robot, hyq().estimator);
  for (int i = 0; i < 3000; ++i)
    est.tick(walk[static_cast<std::size_t>(i)].imu, walk[static_cast<std::size_t>(i)].joints);
  std::vector<double> quiet, flood;
  quiet.reserve(kBlocks * kBlockTicks / 2);
  flood.reserve(kBlocks * kBlockTicks / 2);
  std::uint64_t refused_in_flood = 0;
  std::int64_t flood_ns = 0;
  for (auto _ : state) {
    std::size_t k = 3000;
    for (int block = 0; block < kBlocks; ++block) {
      const bool flooded = block % 2 == 1;
      flooding.store(flooded);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the flood reaches steady state
      const std::uint64_t refused0 = endpoint.statistics().refused_total();
      const std::int64_t t_block = now_ns();
      timespec wake{};
      clock_gettime(CLOCK_MONOTONIC, &wake);
      for (int t = 0; t < kBlockTicks; ++t, ++k) {
        wake.tv_nsec += 1'000'000;
        if (wake.tv_nsec >= 1'000'000'000) {
          wake.tv_nsec -= 1'000'000'000;
          ++wake.tv_sec;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
        const std::int64_t t0 = now_ns();
        Correction c;
        while (ring->pop(c)) (void)est.attach_correction(c);
        est.tick(walk[k].imu, walk[k].joints);
        const std::int64_t t1 = now_ns();
        (flooded ? flood : quiet).push_back(1e-3 * static_cast<double>(t1 - t0));
      }
      if (flooded) {
        refused_in_flood += endpoint.statistics().refused_total() - refused0;
        flood_ns += now_ns() - t_block;
      }
    }
  }
  if (fifo) {
    sched_param normal{};
    (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  }
  state.counters["sched_fifo"] = fifo ? 1.0 : 0.0;
  flooding.store(false);
  done.store(true);
  flooder.join();
  endpoint.stop();
  state.counters["quiet_p50_us"] = percentile(quiet, 0.5);
  state.counters["quiet_p99_us"] = percentile(quiet, 0.99);
  state.counters["quiet_p999_us"] = percentile(quiet, 0.999);
  state.counters["flood_p50_us"] = percentile(flood, 0.5);
  state.counters["flood_p99_us"] = percentile(flood, 0.99);
  state.counters["flood_p999_us"] = percentile(flood, 0.999);
  state.counters["p999_ratio"] = percentile(flood, 0.999) / percentile(quiet, 0.999);
  state.counters["refused_per_s"] =
      flood_ns > 0 ? 1e9 * static_cast<double>(refused_in_flood) / static_cast<double>(flood_ns)
                   : 0.0;
}
BENCHMARK(BM_TickComputeUnderFlood)->Iterations(1)->Unit(benchmark::kMillisecond);

template <typename T, std::size_t N>
void BM_RingPushPop(benchmark::State& state) {
  auto ring = std::make_unique<common::SpscRing<T, N>>();
  T in{};
  T out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ring->push(in));
    benchmark::DoNotOptimize(ring->pop(out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RingPushPop<Correction, 256>)->Name("BM_RingPushPop/correction");
BENCHMARK(BM_RingPushPop<wire::StateStream, 1024>)->Name("BM_RingPushPop/state_stream");

}  // namespace
}  // namespace legato
