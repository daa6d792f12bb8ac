// legato: the firmware binary. Subcommands:
//   legato run --config FILE [--log-dir DIR] [--duration S] [--shm NAME] [--no-rt]
//              [--synthetic-corrections HZ]
//   legato replay DIR           re-run DIR/inputs.bin offline; compare with DIR/states.bin
//   legato profile DIR [--png FILE]   latency percentiles of DIR/telemetry.bin (+ histogram)
// Exit codes: 0 ok, 1 usage or failed check, 2 configuration error (or a bad link key file),
// 3 bus error, 4 no IMU, 5 perception link socket error.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "correction_injector.hpp"
#include "legato/config/load_config.hpp"
#include "legato/drivers/device_set.hpp"
#include "legato/link/key_file.hpp"
#include "legato/link/link_endpoint.hpp"
#include "legato/runtime/alloc_probe.hpp"
#include "legato/runtime/link_bridge.hpp"
#include "legato/runtime/log_writer.hpp"
#include "legato/runtime/replay.hpp"
#include "legato/runtime/rt_loop.hpp"
#include "legato/runtime/rt_setup.hpp"
#include "legato/runtime/state_publisher.hpp"
#include "profile_command.hpp"

namespace {

using namespace legato;
using namespace legato::runtime;

constexpr int kExitUsage = 1;
constexpr int kExitBus = 3;
constexpr int kExitNoImu = 4;
constexpr int kExitLink = 5;

void usage(std::FILE* out) {
  std::fputs(
      "usage:\n"
      "  legato run --config FILE [--log-dir DIR] [--duration S] [--shm NAME] [--no-rt]\n"
      "             [--synthetic-corrections HZ]\n"
      "  legato replay DIR [--without vo|aicp|corrections] [--csv FILE]\n"
      "                              the run's estimate again; --without leaves out those\n"
      "                              corrections (no bit-for-bit check then), --csv writes it\n"
      "  legato profile DIR [--png FILE]\n"
      "  legato keygen FILE          a new perception-link key (mode 0600) for both computers\n",
      out);
}

struct RunArgs {
  std::string config;
  std::string log_dir;
  double duration_s = 0.0;
  std::optional<std::string> shm;
  bool no_rt = false;
  double synthetic_hz = 0.0;
};

bool parse_double(const char* s, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s, &end);
  return errno == 0 && end != s && *end == '\0';
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void print_summary(const RtLoop& loop, const Estimator& est, const drivers::DeviceSet& dev,
                   const RuntimeRings& rings, std::FILE* out) {
  const LoopStatistics& s = loop.statistics();
  const EstimatorCounters& c = est.counters();
  std::fprintf(out,
               "legato: %" PRIu64 " ticks, %" PRIu64 " watchdog expiries in %" PRIu64
               " IMU outages, %" PRIu64 " corrections popped\n",
               s.ticks, s.watchdog_expiries, s.imu_outages, s.corrections_popped);
  std::fprintf(
      out,
      "estimator: lo_updates %" PRIu64 " lo_gated %" PRIu64 " legs_stale %" PRIu64
      " imu_late %" PRIu64 " imu_refused %" PRIu64 " corrections applied %" PRIu64 " gated %" PRIu64
      " attached %" PRIu64 " refused(old/future/invalid/dup/full) %" PRIu64 "/%" PRIu64 "/%" PRIu64
      "/%" PRIu64 "/%" PRIu64 "\n",
      c.lo_updates, c.lo_gated, c.legs_stale, c.imu_late,
      c.imu_refused_non_finite + c.imu_refused_out_of_range + c.imu_refused_not_monotonic,
      c.corrections_applied, c.corrections_gated, c.corrections_attached,
      c.corrections_refused_too_old, c.corrections_refused_in_future, c.corrections_refused_invalid,
      c.corrections_refused_duplicate, c.corrections_refused_pool_full);
  const MountLevelling& m = est.mount_levelling();
  std::fprintf(out, "estimator: IMU mount levelled from the stance feet: %s",
               mount_levelling_name(m.outcome));
  if (m.outcome != MountLevellingOutcome::kOff)
    std::fprintf(out, " (feet plane %.2f deg from gravity, %d feet)", m.angle_rad * 180.0 / M_PI,
                 m.feet);
  std::fprintf(out, "\n");
  const drivers::DeviceStatistics& d = dev.statistics();
  std::fprintf(out,
               "devices: imu_samples %" PRIu64 " imu_lost %" PRIu64 " imu_frames_refused %" PRIu64
               " joint_frames_refused %" PRIu64 " frames_unclaimed %" PRIu64 "\n",
               d.imu_samples, d.imu_lost, d.imu_frames_refused, d.joint_frames_refused,
               d.frames_unclaimed);
  for (std::size_t b = 0; b < dev.num_buses(); ++b) {
    const drivers::BusStatistics& bs = dev.bus(b).statistics();
    std::fprintf(out,
                 "bus %s (%s): state %s rx %" PRIu64 " fd %" PRIu64 " error_frames %" PRIu64
                 " kernel_drops %" PRIu64 " bus_off %" PRIu64 " restarts %" PRIu64
                 " error_passive %" PRIu64 " error_warning %" PRIu64 "\n",
                 dev.bus_name(b).c_str(), dev.bus(b).interface().c_str(),
                 drivers::to_string(dev.bus(b).state()), bs.rx_frames, bs.rx_fd_frames,
                 bs.rx_error_frames, bs.kernel_drops, bs.bus_off, bs.restarts, bs.error_passive,
                 bs.error_warning);
  }
  const drivers::AssemblyStatistics& a = dev.assembly().statistics();
  std::fprintf(out, "assembly: samples %" PRIu64 " all_legs_stale %" PRIu64 " leg_stale", a.samples,
               a.all_legs_stale);
  for (int l = 0; l < est.model().num_legs; ++l) {
    std::fprintf(out, " %" PRIu64, a.leg_stale[static_cast<std::size_t>(l)]);
  }
  std::fprintf(out, "\n");
  for (const std::string& line : dev.decoder_report())
    std::fprintf(out, "decoder %s\n", line.c_str());
  std::fprintf(out,
               "rings dropped: inputs %" PRIu64 " states %" PRIu64 " telemetry %" PRIu64
               " events %" PRIu64 "\n",
               rings.inputs.dropped(), rings.states.dropped(), rings.telemetry.dropped(),
               rings.events.dropped());
  if (alloc_probe_enabled()) {
    std::fprintf(out, "rt_thread_allocations_after_startup %" PRIu64 "\n", alloc_probe_count());
  }
}

int run_command(const RunArgs& args) {
  config::LegatoConfig cfg;
  try {
    cfg = config::load_config(args.config);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "legato: %s\n", e.what());
    return config::kConfigErrorExitCode;
  }
  const RuntimeConfig& rc = cfg.runtime;
  const std::string shm = args.shm.value_or(rc.shm_name);

  std::unique_ptr<drivers::DeviceSet> devices;
  try {
    devices = std::make_unique<drivers::DeviceSet>(cfg.drivers, cfg.robot);
  } catch (const drivers::BusError& e) {
    std::fprintf(stderr, "legato: %s\n", e.what());
    return kExitBus;
  }
  for (const std::string& w : devices->warnings())
    std::fprintf(stderr, "legato: warning: %s\n", w.c_str());

  // Everything the RT thread touches is allocated here, before it starts.
  auto estimator = std::make_unique<Estimator>(cfg.robot, cfg.estimator);
  auto rings = std::make_unique<RuntimeRings>();
  auto corrections = std::make_unique<CorrectionRing>();
  std::unique_ptr<StatePublisher> publisher;
  std::unique_ptr<LogWriter> writer;
  try {
    publisher = std::make_unique<StatePublisher>(shm);
    writer = std::make_unique<LogWriter>(*rings, args.log_dir, read_file(args.config));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legato: %s\n", e.what());
    return kExitUsage;
  }
  LoopOptions lo;
  lo.watchdog_periods = rc.watchdog_periods;
  lo.startup_timeout_s = rc.startup_timeout_s;
  lo.duration_s = args.duration_s;
  RtLoop loop(*estimator, *devices, *publisher, *rings, *corrections, lo);

  // The perception link: its receive thread is the correction ring's one producer.
  std::unique_ptr<CorrectionRingSink<CorrectionRing>> link_sink;
  std::unique_ptr<link::LinkEndpoint> endpoint;
  if (cfg.link.enabled) {
    if (args.synthetic_hz > 0.0) {
      std::fprintf(stderr,
                   "legato: --synthetic-corrections and an enabled link: choose one "
                   "(both would feed the one correction ring)\n");
      return kExitUsage;
    }
    link::Key key{};
    if (!cfg.link.key_file.empty()) {
      std::string error;
      if (!link::load_key_file(cfg.link.key_file, key, error)) {
        std::fprintf(stderr, "legato: %s\n", error.c_str());
        return config::kConfigErrorExitCode;
      }
    } else {
      std::fprintf(stderr,
                   "legato: WARNING: the perception link is UNAUTHENTICATED "
                   "(allow_unauthenticated: true): anyone who can reach port %u can send "
                   "corrections\n",
                   static_cast<unsigned>(cfg.link.bind_port));
    }
    link_sink = std::make_unique<CorrectionRingSink<CorrectionRing>>(*corrections);
    endpoint = std::make_unique<link::LinkEndpoint>(cfg.link, key, *link_sink);
    std::string error;
    if (!endpoint->open(error)) {
      std::fprintf(stderr, "legato: %s\n", error.c_str());
      return kExitLink;
    }
    const double ticks_per_state = 1.0 / (cfg.estimator.nominal_dt_s * cfg.link.state_rate_hz);
    loop.stream_states_to(&endpoint->state_outbox(),
                          std::max(1, static_cast<int>(std::lround(ticks_per_state))));
  }

  // SIGINT/SIGTERM are taken by this (main) thread with sigtimedwait; every other thread
  // inherits the blocked mask, so the RT thread's ppoll is never interrupted by them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  writer->start();
  if (endpoint) endpoint->start();
  std::unique_ptr<CorrectionInjector> injector;
  if (args.synthetic_hz > 0.0) {
    injector = std::make_unique<CorrectionInjector>(*corrections, shm, args.synthetic_hz, 0.5);
  }
  std::atomic<bool> stop{false};
  std::atomic<bool> looping{false};
  std::atomic<bool> finished{false};
  RtSetupResult setup;
  std::thread rt([&] {
    RtOptions ro;
    ro.priority = args.no_rt ? 0 : rc.priority;
    ro.cpu = rc.cpu;
    ro.lock_memory = rc.lock_memory && !args.no_rt;
    setup = make_thread_realtime(ro);
    for (const std::string& w : setup.warnings) push_event(*rings, 0, "WARNING %.110s", w.c_str());
    alloc_probe_arm_this_thread();
    looping.store(true);
    loop.run(stop);
    alloc_probe_disarm_this_thread();
    finished.store(true);
  });
  // "running" is said once the RT thread is in its loop (its memory locked and prefaulted, the
  // buses open since DeviceSet): a supervisor or a test that waits for the line before starting
  // the devices loses no frame to start-up.
  bool said_running = false;
  int signal_seen = 0;
  while (!finished.load()) {
    if (!said_running && looping.load()) {
      std::fprintf(stderr, "legato: running (%s), state in shared memory %s%s%s\n",
                   args.no_rt ? "--no-rt" : "real-time requested", shm.c_str(),
                   args.log_dir.empty() ? "" : ", logs in ", args.log_dir.c_str());
      said_running = true;
    }
    // 5 ms until the loop runs (the line above), then 50 ms: how soon a stop signal is seen.
    timespec ts{0, said_running ? 50'000'000 : 5'000'000};
    const int sig = sigtimedwait(&stop_signals, nullptr, &ts);
    if (sig > 0) {
      signal_seen = sig;
      stop.store(true);
    }
  }
  rt.join();
  injector.reset();
  if (endpoint) endpoint->stop();
  writer->stop();
  for (const std::string& w : setup.warnings)
    std::fprintf(stderr, "legato: WARNING: %s\n", w.c_str());
  if (signal_seen != 0)
    std::fprintf(stderr, "legato: %s: clean shutdown\n", strsignal(signal_seen));
  print_summary(loop, *estimator, *devices, *rings, stdout);
  if (endpoint) {
    const link::ClockOffsetEstimate c = endpoint->clock_offset();
    std::fprintf(stdout,
                 "link: clock offset %s %.3f ms +- %.3f ms, outbox dropped %" PRIu64
                 ", corrections left in the ring %zu\n",
                 c.valid ? "valid" : "NOT valid", 1e-6 * static_cast<double>(c.offset_ns),
                 1e-6 * static_cast<double>(c.uncertainty_ns), endpoint->state_outbox().dropped(),
                 corrections->size_approx());
    std::istringstream lines(endpoint->statistics().summary());
    for (std::string line; std::getline(lines, line);)
      std::fprintf(stdout, "link %s\n", line.c_str());
  }
  std::fflush(stdout);
  return loop.statistics().imu_never_arrived ? kExitNoImu : 0;
}

int replay_command(const std::string& dir, const std::string& without, const std::string& csv) {
  ReplayOptions options;
  if (without == "vo") {
    options.visual_odometry = false;
  } else if (without == "aicp") {
    options.aicp = false;
  } else if (without == "corrections") {
    options.visual_odometry = options.aicp = false;
  } else if (!without.empty()) {
    std::fprintf(stderr, "legato replay: --without takes vo, aicp or corrections, not '%s'\n",
                 without.c_str());
    return kExitUsage;
  }
  try {
    const ReplayResult r = replay_run(dir, options);
    std::printf("replayed %" PRIu64 " ticks, %" PRIu64 " corrections", r.ticks, r.corrections);
    if (!without.empty())
      std::printf(", %" PRIu64 " left out (--without %s)", r.left_out, without.c_str());
    std::printf("\n");
    if (!csv.empty()) {
      write_states_csv(r.states, csv);
      std::printf("states: %s\n", csv.c_str());
    }
    if (r.tick_gaps > 0) {
      std::printf("the input log misses %" PRIu64 " ticks (ring overflow): not comparable\n",
                  r.tick_gaps);
      return kExitUsage;
    }
    if (!without.empty()) return 0;  // a different estimate by design: nothing to compare
    if (!r.have_reference) {
      std::printf("no states.bin to compare with\n");
      return 0;
    }
    if (r.first_mismatch != UINT64_MAX) {
      std::printf("DIFFERENT: first differing state at tick %" PRIu64 " (%" PRIu64 " compared)\n",
                  r.first_mismatch, r.compared);
      return kExitUsage;
    }
    std::printf("identical: %" PRIu64 " of %" PRIu64 " states equal bit for bit\n", r.compared,
                r.ticks);
    return r.compared == r.ticks ? 0 : kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legato replay: %s\n", e.what());
    return kExitUsage;
  }
}

int profile_command(const std::string& dir, const std::string& png) {
  try {
    const ProfileFigures p = profile_run(dir, png);
    print_profile(p, stdout);
    if (!png.empty()) std::printf("histogram: %s\n", png.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legato profile: %s\n", e.what());
    return kExitUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "replay" && argc >= 3) {
    std::string without, csv;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--without" && i + 1 < argc) {
        without = argv[++i];
      } else if (a == "--csv" && i + 1 < argc) {
        csv = argv[++i];
      } else {
        std::fprintf(stderr, "legato replay: unknown or incomplete option '%s'\n", a.c_str());
        usage(stderr);
        return kExitUsage;
      }
    }
    return replay_command(argv[2], without, csv);
  }
  if (cmd == "keygen" && argc == 3) {
    std::string error;
    if (!link::write_new_key_file(argv[2], error)) {
      std::fprintf(stderr, "legato: %s\n", error.c_str());
      return kExitUsage;
    }
    std::printf(
        "legato: wrote a new link key to %s (mode 0600); copy it to the perception "
        "computer with the same mode, and set link.key_file on both\n",
        argv[2]);
    return 0;
  }
  if (cmd == "profile" && (argc == 3 || (argc == 5 && std::strcmp(argv[3], "--png") == 0))) {
    return profile_command(argv[2], argc == 5 ? argv[4] : "");
  }
  if (cmd == "run") {
    RunArgs a;
    for (int i = 2; i < argc; ++i) {
      const std::string k = argv[i];
      const bool has_value = i + 1 < argc;
      if (k == "--config" && has_value) {
        a.config = argv[++i];
      } else if (k == "--log-dir" && has_value) {
        a.log_dir = argv[++i];
      } else if (k == "--shm" && has_value) {
        a.shm = argv[++i];
      } else if (k == "--no-rt") {
        a.no_rt = true;
      } else if ((k == "--duration" || k == "--synthetic-corrections") && has_value &&
                 parse_double(argv[i + 1], k == "--duration" ? a.duration_s : a.synthetic_hz) &&
                 a.duration_s >= 0.0 && a.synthetic_hz >= 0.0 && a.synthetic_hz <= 100.0) {
        ++i;  // --synthetic-corrections 0 leaves them off
      } else {
        std::fprintf(stderr, "legato run: bad argument '%s'\n", k.c_str());
        usage(stderr);
        return kExitUsage;
      }
    }
    if (a.config.empty()) {
      std::fprintf(stderr, "legato run: --config FILE is required\n");
      return kExitUsage;
    }
    return run_command(a);
  }
  usage(stderr);
  return kExitUsage;
}
