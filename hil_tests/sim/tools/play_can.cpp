#include "play_can.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include "legato/drivers/bus_factory.hpp"
#include "legato/drivers/device_encoders.hpp"
#include "legato/drivers/socketcan_bus.hpp"
#include "legato/sim/camera_rig.hpp"
#include "legato/sim/camera_stream.hpp"
#include "legato/sim/lidar_stream.hpp"
#include "legato/sim/prepared_play.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/world.hpp"

namespace legato::tools {
namespace {

constexpr TimeNs kNs = 1'000'000'000;

bool parse_number(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(out);
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(c, start);
    parts.push_back(s.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

void sleep_until(TimeNs t) {
  timespec ts{static_cast<time_t>(t / kNs), static_cast<long>(t % kNs)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool active(const PlayFault& f, double t) { return t >= f.start_s && t < f.start_s + f.duration_s; }

}  // namespace

std::string parse_play_fault(const std::string& text, const config::LegatoConfig& cfg,
                             PlayFault& out) {
  const std::size_t at = text.find('@');
  if (at == std::string::npos) return "fault '" + text + "' has no @TIME";
  const std::string kind = text.substr(0, at);
  const std::vector<std::string> args = split(text.substr(at + 1), ':');
  auto number = [&](std::size_t i, double& v) {
    return i < args.size() && parse_number(args[i], v) && v >= 0.0;
  };
  auto bus = [&](std::size_t i) { return i < args.size() ? cfg.drivers.find_bus(args[i]) : -1; };
  out = PlayFault{};
  if (!number(0, out.start_s)) return "fault '" + text + "': bad start time";
  if (kind == "imu-gap" && args.size() == 2 && number(1, out.duration_s)) {
    out.kind = PlayFault::Kind::kImuGap;
  } else if ((kind == "bus-silent" || kind == "bus-off") && args.size() == 3 &&
             number(1, out.duration_s) && (out.bus = bus(2)) >= 0) {
    out.kind = kind == "bus-off" ? PlayFault::Kind::kBusOff : PlayFault::Kind::kBusSilent;
  } else if (kind == "garbage" && args.size() == 3 && number(1, out.duration_s) &&
             number(2, out.rate_hz)) {
    out.kind = PlayFault::Kind::kGarbage;
  } else if (kind == "error-passive" && args.size() == 3 && number(1, out.duration_s) &&
             (out.bus = bus(2)) >= 0) {
    out.kind = PlayFault::Kind::kErrorPassive;
  } else {
    return "fault '" + text +
           "': expected imu-gap@T:D, bus-silent@T:D:BUS, bus-off@T:D:BUS, garbage@T:D:HZ or "
           "error-passive@T:D:BUS (BUS: a bus name of the config)";
  }
  return "";
}

PlayResult play_can(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                    const PlayOptions& o) {
  // 1. Simulate the run (not real time).
  const sim::World world(scenario.world);
  sim::SimulatorSpec s;
  s.motion = scenario.motion;
  s.motion.world = &world;
  s.gait = scenario.gait;
  if (!sim::imu_profile_by_name(o.imu, s.imu)) throw std::runtime_error("unknown IMU " + o.imu);
  s.joints = sim::hyq_joint_sensors();
  s.seed = o.seed;
  s.rate_hz = o.rate_hz;
  if (!o.vibration) s.vibration = sim::ImpactVibration::none();
  sim::RobotSimulator simulator(cfg.robot, cfg.nominal_q, s);
  const long n = std::lround(o.duration_s * s.rate_hz);
  sim::PreparedPlay run;
  PlayResult r;
  // The camera, when streamed: rendered here from the true state (as `legato-sim record` does),
  // its images written ahead; only the rows of frames.csv are published in real time.
  std::optional<sim::CameraStreamWriter> stream;
  std::optional<sim::StereoCamera> camera;
  sim::CameraFrame frame;
  double latency_s = 0.0;
  if (!o.camera_stream_dir.empty()) {
    sim::StereoCameraSpec spec =
        sim::camera_spec_for_size(o.camera_width, o.camera_height, o.camera_rate_hz);
    spec.seed = o.seed ^ 0x63616dULL;
    latency_s = spec.latency_s;
    stream.emplace(o.camera_stream_dir, spec);
    camera.emplace(spec, world);
  }
  auto camera_tick = [&](long i) {
    return std::lround(static_cast<double>(i) * s.rate_hz / o.camera_rate_hz);
  };
  // The LIDAR, when streamed: its lines cast from the true motion ahead (as `legato-sim record`
  // does), with times from the run's start; moved onto CLOCK_MONOTONIC when published.
  std::optional<sim::LidarStreamWriter> lidar_stream;
  std::optional<sim::SpinningLidar> lidar;
  double lidar_rate_hz = 0.0;
  if (!o.lidar_stream_dir.empty()) {
    sim::SpinningLidarSpec spec;
    spec.spindle_rpm = scenario.lidar_rpm;
    spec.seed = o.seed ^ 0x6c6964ULL;
    lidar_rate_hz = spec.scan_rate_hz;
    lidar_stream.emplace(o.lidar_stream_dir, spec);
    lidar.emplace(spec, world);
  }
  const sim::BaseMotion& motion = simulator.motion();
  const sim::BasePoseAt truth_pose_at = [&motion](double t, Mat3& R, Vec3& p) {
    const sim::BasePose bp = motion.pose(t);
    R = bp.rotation;
    p = bp.position;
  };
  const auto render0 = std::chrono::steady_clock::now();
  if (!o.prepared_dir.empty()) {
    r.prepared_loaded = sim::load_prepared_play(o.prepared_dir, o.prepared_key, run,
                                                stream ? o.camera_stream_dir : "", r.prepared_why);
    // The key holds the duration and the rate: another sample count is a damaged file.
    if (r.prepared_loaded && run.ticks.size() != static_cast<std::size_t>(n)) {
      r.prepared_loaded = false;
      r.prepared_why = "the prepared run in " + o.prepared_dir + " has another number of samples";
      run = sim::PreparedPlay{};
    }
  }
  std::vector<sim::PlayTick>& ticks = run.ticks;
  std::vector<sim::PlayFrame>& stream_frames = run.frames;
  std::vector<sim::LidarScan>& lidar_lines = run.lidar_lines;
  if (!r.prepared_loaded) ticks.resize(static_cast<std::size_t>(n));
  for (long k = 0; k < n && !r.prepared_loaded; ++k) {
    const sim::SimSample& smp = simulator.step();
    const bool streaming = static_cast<double>(k) / s.rate_hz <= o.duration_s - o.stream_tail_s;
    if (camera && streaming && k == camera_tick(static_cast<long>(stream_frames.size()))) {
      sim::render_at_sample(*camera, simulator, cfg.robot, smp.truth, simulator.time_s(), frame);
      stream->write_images(static_cast<long>(stream_frames.size()), frame);
      stream_frames.push_back({k, frame.ambient, frame.blur_px});
    }
    // Line i starts at i / 40 s whatever the sample rate (its beams are cast from the true
    // motion at their own times), once the simulation has reached it.
    while (lidar && streaming &&
           static_cast<double>(lidar_lines.size()) / lidar_rate_hz <=
               static_cast<double>(k) / s.rate_hz) {
      const double t_line = static_cast<double>(lidar_lines.size()) / lidar_rate_hz;
      lidar_lines.emplace_back();
      lidar->scan(t_line, 0, truth_pose_at, lidar_lines.back());
    }
    sim::PlayTick& t = ticks[static_cast<std::size_t>(k)];
    t.imu = smp.imu;
    t.joints = smp.joints;
    t.position = smp.truth.position;
    t.orientation = smp.truth.orientation;
    if (k > 0)
      run.distance_m += (t.position - ticks[static_cast<std::size_t>(k - 1)].position).norm();
  }
  if (!r.prepared_loaded && !o.prepared_dir.empty())
    sim::save_prepared_play(o.prepared_dir, o.prepared_key, run, stream ? o.camera_stream_dir : "");
  r.distance_m = run.distance_m;

  if (camera || lidar || !o.prepared_dir.empty())
    r.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - render0).count();
  if (o.prepare_only) return r;

  // 2. Open the buses (sending side: no filters, no error frames).
  const drivers::DeviceEncoders encoders(cfg.drivers);
  std::vector<std::unique_ptr<drivers::CanBus>> buses;
  for (drivers::BusConfig b : cfg.drivers.buses) {
    // Over UDP the player is the gateway: it receives on legato's remote and sends to its local.
    if (b.transport == drivers::BusTransport::kCannelloni) std::swap(b.local, b.remote);
    b.timestamps = drivers::RxTimestamps::kNone;
    b.rx_buffer_bytes = 0;
    // The sending side receives nothing it wants: a filter no frame matches.
    buses.push_back(drivers::open_bus(b, {drivers::CanFilter{0x7FF, 0x7FF, false}}, false));
  }
  auto send = [&](int bus, const drivers::CanFrame& f) {
    if (buses[static_cast<std::size_t>(bus)]->send(f)) {
      ++r.frames_sent;
    } else {
      ++r.send_failures;
    }
  };
  auto error_frame = [&](int bus, std::uint32_t cls, std::uint8_t ctrl) {
    drivers::CanFrame e;
    e.error = true;
    e.id = cls;
    e.len = 8;
    e.data[1] = ctrl;
    send(bus, e);
  };
  std::mt19937_64 rng(o.seed * 7919 + 17);
  std::vector<double> garbage_debt(o.faults.size(), 0.0);
  std::vector<bool> bus_off_sent(o.faults.size(), false), restart_sent(o.faults.size(), false);

  // 3. Play: sample k at t0 + k / rate, joints first (as drives answer before the IMU's next
  // output), then the IMU frames.
  const auto period = static_cast<TimeNs>(std::llround(1e9 / s.rate_hz));
  const TimeNs t0 = drivers::monotonic_now_ns() + static_cast<TimeNs>(o.start_delay_s * 1e9);
  std::vector<drivers::BusFrame> frames;
  frames.reserve(64);
  std::vector<drivers::CanFrame> batch;
  batch.reserve(64);
  // The camera stream's publisher: a thread of normal priority (the player runs at SCHED_FIFO;
  // threads inherit it), each row at the frame's arrival time on CLOCK_MONOTONIC.
  std::thread publisher;
  std::atomic<bool> abandon{false};  // the play failed: stop publishing
  if (stream) {
    stream->open();
    publisher = std::thread([&] {
      const sched_param normal{};
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
      const auto latency_ns = static_cast<TimeNs>(std::llround(latency_s * 1e9));
      for (std::size_t i = 0; i < stream_frames.size(); ++i) {
        const sim::PlayFrame& f = stream_frames[i];
        const TimeNs capture = t0 + f.tick * period;
        for (TimeNs now = drivers::monotonic_now_ns(); now < capture + latency_ns && !abandon;
             now = drivers::monotonic_now_ns())
          sleep_until(std::min(capture + latency_ns, now + kNs / 10));
        if (abandon) return;
        stream->publish(static_cast<long>(i), capture, capture + latency_ns, f.ambient, f.blur_px);
        ++r.camera_frames;
      }
    });
  }
  // The LIDAR stream's publisher, likewise: each line at the end of its last beam.
  std::thread lidar_publisher;
  if (lidar_stream) {
    lidar_stream->open();
    lidar_publisher = std::thread([&] {
      const sched_param normal{};
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
      for (std::size_t i = 0; i < lidar_lines.size(); ++i) {
        sim::LidarScan& line = lidar_lines[i];
        line.start_time_ns += t0;
        const TimeNs arrival =
            line.start_time_ns +
            line.beam_period_ns *
                static_cast<TimeNs>(std::max<std::size_t>(line.ranges.size(), 1) - 1);
        for (TimeNs now = drivers::monotonic_now_ns(); now < arrival && !abandon;
             now = drivers::monotonic_now_ns())
          sleep_until(std::min(arrival, now + kNs / 10));
        if (abandon) return;
        lidar_stream->publish(static_cast<long>(i), line);
        ++r.lidar_lines;
      }
    });
  }
  // Joins the publishers however the play ends (a send that throws included), then ends the
  // streams (abandoned when the play failed).
  struct PublisherJoin {
    std::thread& camera_thread;
    std::thread& lidar_thread;
    std::atomic<bool>& abandon;
    std::optional<sim::CameraStreamWriter>& camera_writer;
    std::optional<sim::LidarStreamWriter>& lidar_writer;
    void operator()() {
      if (camera_thread.joinable()) camera_thread.join();
      if (lidar_thread.joinable()) lidar_thread.join();
      if (camera_writer) camera_writer->finish();
      if (lidar_writer) lidar_writer->finish();
    }
    ~PublisherJoin() {
      abandon = true;
      (*this)();
    }
  } join_publisher{publisher, lidar_publisher, abandon, stream, lidar_stream};
  for (long k = 0; k < n; ++k) {
    const TimeNs due = t0 + k * period;
    sleep_until(due);
    const TimeNs now = drivers::monotonic_now_ns();
    const double late_ms = static_cast<double>(now - due) * 1e-6;
    if (late_ms > 1.0) ++r.late_ticks;
    r.max_lateness_ms = std::max(r.max_lateness_ms, late_ms);
    const double t = static_cast<double>(k) / s.rate_hz;
    const sim::PlayTick& tk = ticks[static_cast<std::size_t>(k)];
    bool imu_gap = false;
    std::vector<bool> silent(buses.size(), false);
    for (std::size_t i = 0; i < o.faults.size(); ++i) {
      const PlayFault& f = o.faults[i];
      if (f.kind == PlayFault::Kind::kImuGap && active(f, t)) imu_gap = true;
      if (f.kind == PlayFault::Kind::kBusSilent && active(f, t))
        silent[static_cast<std::size_t>(f.bus)] = true;
      if (f.kind == PlayFault::Kind::kErrorPassive) {
        if (active(f, t) && !bus_off_sent[i]) {
          error_frame(f.bus, 0x004, 0x10 | 0x20);  // CAN_ERR_CRTL: RX and TX passive
          bus_off_sent[i] = true;
        } else if (!active(f, t) && bus_off_sent[i] && !restart_sent[i]) {
          error_frame(f.bus, 0x004, 0x40);  // CAN_ERR_CRTL_ACTIVE: back to error-active
          restart_sent[i] = true;
        }
      }
      if (f.kind == PlayFault::Kind::kBusOff) {
        if (active(f, t)) {
          silent[static_cast<std::size_t>(f.bus)] = true;
          if (!bus_off_sent[i]) {
            error_frame(f.bus, 0x040, 0);  // CAN_ERR_BUSOFF
            bus_off_sent[i] = true;
          }
        } else if (bus_off_sent[i] && !restart_sent[i]) {
          error_frame(f.bus, 0x100, 0);  // CAN_ERR_RESTARTED
          restart_sent[i] = true;
        }
      }
    }
    frames.clear();
    encoders.encode_joints(tk.joints, frames);
    if (!imu_gap)
      encoders.encode_imu(tk.imu, static_cast<std::uint64_t>(k), tk.imu.time_ns, frames);
    // One sendmmsg per bus and tick: under software emulation (the HIL VM) a syscall per frame
    // costs more than the whole estimator tick.
    // Joint buses first, the IMU's last: its frame drives legato's tick (as on the robot, where
    // the drives answer before the IMU's next output).
    for (std::size_t i = 0; i < buses.size(); ++i) {
      const std::size_t b = (i + static_cast<std::size_t>(encoders.imu_bus()) + 1) % buses.size();
      if (silent[b]) continue;
      batch.clear();
      for (const drivers::BusFrame& bf : frames) {
        if (static_cast<std::size_t>(bf.bus) == b) batch.push_back(bf.frame);
      }
      const std::size_t ok = buses[b]->send_batch(batch);
      r.frames_sent += static_cast<long>(ok);
      r.send_failures += static_cast<long>(batch.size() - ok);
    }
    for (std::size_t i = 0; i < o.faults.size(); ++i) {
      const PlayFault& f = o.faults[i];
      if (f.kind != PlayFault::Kind::kGarbage || !active(f, t)) continue;
      garbage_debt[i] += f.rate_hz / s.rate_hz;
      for (; garbage_debt[i] >= 1.0; garbage_debt[i] -= 1.0) {
        // Half the garbage is random; the other half reuses the identifier of a real frame of
        // this tick with random bytes (and, for classic frames, a random length): it passes the
        // kernel's filters and reaches the decoders.
        drivers::CanFrame g;
        int bus = static_cast<int>(rng() % buses.size());
        if ((rng() & 1u) != 0 && !frames.empty()) {
          const drivers::BusFrame& real = frames[rng() % frames.size()];
          bus = real.bus;
          g = real.frame;
          if (!g.fd) g.len = static_cast<std::uint8_t>(rng() % 9);
        } else {
          g.extended = (rng() & 3u) == 0;
          g.id = static_cast<std::uint32_t>(rng()) & (g.extended ? 0x1FFFFFFFu : 0x7FFu);
          g.len = static_cast<std::uint8_t>(rng() % 9);
        }
        for (std::size_t b = 0; b < g.len; ++b) g.data[b] = static_cast<std::uint8_t>(rng());
        send(bus, g);
        ++r.garbage_sent;
      }
    }
    ++r.samples;
  }

  // Played: what follows (the streams' last frames, writing the truth) runs at normal priority.
  // At the SCHED_FIFO the player runs at (above legato's) it kept legato off its last sample for
  // as long as the truth file took to write (0.26-0.5 s in the HIL VM).
  const sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  join_publisher();  // the last frames arrive up to the camera's latency after the last sample,
                     // the last line at the end of its beams

  // 4. Ground truth, stamped with the send time of each IMU sample (the clock legato maps the
  // device's sample time onto).
  if (!o.truth_csv.empty()) {
    std::FILE* f = std::fopen(o.truth_csv.c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + o.truth_csv);
    std::fprintf(f, "time_ns,device_time_ns,x,y,z,qw,qx,qy,qz\n");
    for (long k = 0; k < n; ++k) {
      const sim::PlayTick& tk = ticks[static_cast<std::size_t>(k)];
      const TimeNs when = t0 + k * period;  // the schedule (a gap sample was never sent)
      std::fprintf(f, "%lld,%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                   static_cast<long long>(when), static_cast<long long>(tk.imu.time_ns),
                   tk.position.x(), tk.position.y(), tk.position.z(), tk.orientation.w(),
                   tk.orientation.x(), tk.orientation.y(), tk.orientation.z());
    }
    std::fclose(f);
  }
  return r;
}

}  // namespace legato::tools
