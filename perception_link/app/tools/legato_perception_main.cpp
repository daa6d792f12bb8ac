// legato-perception: the perception computer's program (paper §V). It reads grey + depth images,
// runs the visual odometry, and sends each N-frame window (eq. 6) to legato over the
// authenticated link, taking legato's state stream as the VO's motion prior. With --lidar it
// also runs AICP (§V-C) on a thread of its own: the spinning LIDAR's lines placed with legato's
// state stream, each half-revolution aligned, and each aligned sweep sent as an AICP pose. A
// source is a recorded dataset (replayed on this computer's clock) or the simulator's live
// stream (`legato-sim play --camera-stream DIR --lidar-stream DIR2`: its times are on
// CLOCK_MONOTONIC already).
//
//   legato-perception [--source DIR] [--layout legato|euroc|kitti|tum] [--lidar DIR]
//                     [--config FILE] [--out windows.csv] [--log frames.csv]
//                     [--aicp-out sweeps.csv] [--poses FILE] [--pace realtime|fast] [--no-link]
//                     [--stream-timeout S]
//
// --poses (with --no-link): the base poses the LIDAR lines are placed with come from a CSV file
// (time_ns, x, y, z, qw, qx, qy, qz; a dataset's ground_truth.csv) instead of the state stream.
// A frame that cannot be used (missing or corrupt file, wrong size, empty depth) or a LIDAR line
// that cannot (wrong beam count, times going back) is refused with a message and counted; the
// program keeps going. Exit codes: 0 done, 1 usage, 2 config or source error, 5 link error (the
// port cannot be bound).
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "legato/aicp/lidar_dataset.hpp"
#include "legato/aicp/odometry_track.hpp"
#include "legato/config/perception_config.hpp"
#include "legato/link/key_file.hpp"
#include "legato/link/link_endpoint.hpp"
#include "legato/perception/lidar_aicp_loop.hpp"
#include "legato/perception/pose_track.hpp"
#include "legato/perception/state_prior_buffer.hpp"
#include "legato/perception/vo_wire.hpp"
#include "legato/vo/frame_source.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace {

using namespace legato;

constexpr int kExitUsage = 1;
constexpr int kExitSource = 2;
constexpr int kExitLink = 5;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int /*sig*/) { g_stop.store(true); }

struct Args {
  std::string source, layout, config, out, log, lidar, aicp_out, poses;
  bool realtime = false;
  bool pace_given = false;
  bool no_link = false;
  double stream_timeout_s = 20.0;  // a live stream with no new frame for this long has stopped
};

void usage() {
  std::fprintf(
      stderr,
      "usage: legato-perception [--source DIR] [--layout legato|euroc|kitti|tum] [--lidar DIR]\n"
      "                         [--config FILE] [--out windows.csv] [--log frames.csv]\n"
      "                         [--aicp-out sweeps.csv] [--poses FILE] [--pace realtime|fast]\n"
      "                         [--no-link] [--stream-timeout S]\n"
      "       (at least one of --source and --lidar; --poses needs --no-link)\n");
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string pace;
    if (k == "--source") {
      if (!value(a.source)) return false;
    } else if (k == "--layout") {
      if (!value(a.layout)) return false;
    } else if (k == "--config") {
      if (!value(a.config)) return false;
    } else if (k == "--out") {
      if (!value(a.out)) return false;
    } else if (k == "--log") {
      if (!value(a.log)) return false;
    } else if (k == "--lidar") {
      if (!value(a.lidar)) return false;
    } else if (k == "--aicp-out") {
      if (!value(a.aicp_out)) return false;
    } else if (k == "--poses") {
      if (!value(a.poses)) return false;
    } else if (k == "--pace") {
      if (!value(pace) || (pace != "realtime" && pace != "fast")) return false;
      a.realtime = pace == "realtime";
      a.pace_given = true;
    } else if (k == "--stream-timeout") {
      std::string v;
      if (!value(v)) return false;
      char* end = nullptr;
      a.stream_timeout_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(a.stream_timeout_s > 0.0)) return false;
    } else if (k == "--no-link") {
      a.no_link = true;
    } else {
      return false;
    }
  }
  if (!a.poses.empty() && !a.no_link) return false;
  return !a.source.empty() || !a.lidar.empty();
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Why the VO would refuse this frame, in words (it only says kBadInput).
std::string describe_bad_frame(const vo::SourceFrame& f, const vo::PinholeCamera& cam) {
  if (f.grey.empty()) return "the grey image is empty";
  if (f.depth.empty()) return "the depth image is empty";
  if (f.grey.type() != CV_8UC1) return "the grey image is not 8-bit single-channel";
  if (f.depth.type() != CV_32FC1) return "the depth image is not float metres";
  if (f.grey.cols != cam.width || f.grey.rows != cam.height)
    return "grey image of " + std::to_string(f.grey.cols) + "x" + std::to_string(f.grey.rows) +
           ", the camera is " + std::to_string(cam.width) + "x" + std::to_string(cam.height);
  if (f.depth.size() != f.grey.size())
    return "depth image of " + std::to_string(f.depth.cols) + "x" + std::to_string(f.depth.rows) +
           ", the grey image is " + std::to_string(f.grey.cols) + "x" + std::to_string(f.grey.rows);
  return "its capture time is not after the key frame's";
}

/// Takes the state stream for the VO prior and for placing LIDAR lines; legato-perception
/// accepts no corrections.
class PerceptionHandlers final : public link::LinkHandlers {
 public:
  PerceptionHandlers(perception::StatePriorBuffer& b, aicp::OdometryTrack& t)
      : buffer_(b), track_(t) {}
  bool on_correction(const wire::Message& /*correction*/) override { return true; }
  void on_state(const wire::StateStream& s) override {
    buffer_.push(s);
    if (s.status != 1U) return;  // the estimator is not running yet: no pose to give
    track_.push(s.time_ns, Quat(s.rotation[0], s.rotation[1], s.rotation[2], s.rotation[3]),
                Vec3(s.position[0], s.position[1], s.position[2]),
                Vec3(s.velocity[0], s.velocity[1], s.velocity[2]));
  }

 private:
  perception::StatePriorBuffer& buffer_;
  aicp::OdometryTrack& track_;
};

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

/// A file for writing, or a message and null.
File open_output(const std::string& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f)
    std::fprintf(stderr, "legato-perception: cannot write %s: %s\n", path.c_str(),
                 std::strerror(errno));
  return f;
}

/// The AICP thread one step below the VO's: a sweep's alignment takes a few hundred ms every 3 s,
/// the VO has a frame every 100-200 ms, and on a computer with fewer cores than threads the frames
/// go first. Under a real-time policy (legato-perception started with chrt): one priority below.
/// Under SCHED_OTHER: 5 nice levels above the process's (a third of the VO's share when both want
/// the CPU), as this thread's own nice value (Linux's nice is per thread).
void below_the_vo() {
  int policy = 0;
  sched_param p{};
  if (pthread_getschedparam(pthread_self(), &policy, &p) != 0) return;
  if (policy == SCHED_FIFO || policy == SCHED_RR) {
    if (p.sched_priority <= 1) return;
    p.sched_priority -= 1;
    if (pthread_setschedparam(pthread_self(), policy, &p) != 0)
      std::fprintf(stderr, "legato-perception: could not lower the AICP thread's priority\n");
    return;
  }
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int nice_now = getpriority(PRIO_PROCESS, tid);
  if (errno != 0 || setpriority(PRIO_PROCESS, tid, std::min(nice_now + 5, 19)) != 0)
    std::fprintf(stderr, "legato-perception: could not raise the AICP thread's nice value\n");
}

/// A recording's times moved onto this computer's monotonic clock, the same shift for the
/// camera and the LIDAR: the first item to ask fixes it (its time is "now").
class RecordingClock {
 public:
  std::int64_t offset_for(std::int64_t t_ns) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!set_) {
      offset_ns_ = monotonic_ns() - t_ns;
      set_ = true;
    }
    return offset_ns_;
  }

 private:
  std::mutex mutex_;
  bool set_ = false;
  std::int64_t offset_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    usage();
    return kExitUsage;
  }
  config::PerceptionConfig cfg;
  if (!args.config.empty()) {
    try {
      cfg = config::load_perception_config(args.config);
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "legato-perception: %s\n", e.what());
      return kExitSource;
    }
  }
  std::string error;
  std::unique_ptr<vo::FrameSource> source;
  if (!args.source.empty()) {
    source = vo::open_frame_source(args.source, args.layout, error);
    if (!source) {
      std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
      return kExitSource;
    }
    const vo::SourceInfo& info = source->info();
    source->set_stop_flag(&g_stop);
    source->set_idle_timeout(args.stream_timeout_s);
    if (info.live) {
      std::printf("legato-perception: live %s stream %s, %dx%d, fx %.1f\n", info.layout.c_str(),
                  args.source.c_str(), info.camera.width, info.camera.height, info.camera.fx);
    } else {
      std::printf("legato-perception: %s sequence %s, %zu frames, %dx%d, fx %.1f\n",
                  info.layout.c_str(), args.source.c_str(), info.frames, info.camera.width,
                  info.camera.height, info.camera.fx);
    }
  }
  std::unique_ptr<aicp::LidarDatasetReader> lidar;
  if (!args.lidar.empty()) {
    lidar = aicp::LidarDatasetReader::open(args.lidar, error);
    if (!lidar) {
      std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
      return kExitSource;
    }
    lidar->set_stop_flag(&g_stop);
    lidar->set_idle_timeout(args.stream_timeout_s);
    const aicp::LidarDatasetInfo& li = lidar->info();
    std::printf("legato-perception: %s %s, %d beams, %.0f Hz lines, spindle %.1f rpm\n",
                li.live ? "live LIDAR stream" : "LIDAR of the dataset", args.lidar.c_str(),
                li.geometry.beams, li.scan_rate_hz, li.spindle_rpm);
  }
  perception::PoseTrack pose_file;
  if (!args.poses.empty() && !pose_file.load(args.poses, error)) {
    std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
    return kExitSource;
  }
  std::fflush(stdout);

  perception::StatePriorBuffer states;
  aicp::OdometryTrack track;
  PerceptionHandlers handlers(states, track);
  std::unique_ptr<link::LinkEndpoint> endpoint;
  if (cfg.link.enabled && !args.no_link) {
    link::Key key{};
    if (!cfg.link.key_file.empty()) {
      if (!link::load_key_file(cfg.link.key_file, key, error)) {
        std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
        return kExitSource;
      }
    } else {
      std::fprintf(stderr, "legato-perception: WARNING: the perception link is UNAUTHENTICATED\n");
    }
    endpoint = std::make_unique<link::LinkEndpoint>(cfg.link, key, handlers);
    if (!endpoint->open(error)) {
      std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
      return kExitLink;
    }
    endpoint->start();
    if (!args.pace_given) args.realtime = true;  // the times must be now-ish for legato
  }
  if (lidar && !endpoint && args.poses.empty()) {
    std::fprintf(stderr,
                 "legato-perception: --lidar needs the base poses to place its lines with: "
                 "legato's state stream (the link: not with --no-link or link.enabled false) or "
                 "--poses FILE\n");
    return kExitUsage;
  }

  File out, log, sweeps;
  if (!args.out.empty() && !(out = open_output(args.out))) return kExitSource;
  if (!args.log.empty() && !(log = open_output(args.log))) return kExitSource;
  if (!args.aicp_out.empty() && !(sweeps = open_output(args.aicp_out))) return kExitSource;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // The link's correction queue has one producer: the VO and the AICP thread take turns.
  std::mutex send_mutex;
  auto send = [&](const wire::Message& m) {
    const std::lock_guard<std::mutex> lock(send_mutex);
    return endpoint->send_correction(m);
  };
  RecordingClock recording_clock;

  // AICP: on a thread of its own when the VO runs too.
  std::unique_ptr<perception::LidarAicpLoop> aicp_loop;
  std::thread aicp_thread;
  if (lidar) {
    perception::LidarAicpHooks hooks;
    if (!lidar->info().live && (args.realtime || endpoint))
      hooks.offset_for = [&](std::int64_t t) { return recording_clock.offset_for(t); };
    if (endpoint) {
      // The lines placed with legato's published pose, or its odometry position
      // (aicp.place_with_odometry: jump-free through corrections; docs/aicp.md).
      hooks.pose_at = [&track, &cfg](std::int64_t t, Mat3& R, Vec3& p) {
        if (!track.odometry_at(t, R, p)) return false;
        if (cfg.aicp.place_with_odometry) return true;
        Vec3 offset;
        if (!track.world_offset_at(t, offset)) return false;
        p += offset;
        return true;
      };
      if (cfg.aicp.place_with_odometry) {
        hooks.world_offset_at = [&track](std::int64_t t, Vec3& offset) {
          return track.world_offset_at(t, offset);
        };
      }
      hooks.covered_until = [&track] { return track.latest_ns(); };
      hooks.send = [&](const wire::AicpPose& m) { return send(wire::Message{m}); };
    } else {
      hooks.pose_at = [&pose_file](std::int64_t t, Mat3& R, Vec3& p) {
        return pose_file.pose_at(t, R, p);
      };
    }
    hooks.realtime = args.realtime;
    aicp_loop = std::make_unique<perception::LidarAicpLoop>(*lidar, cfg.aicp, std::move(hooks),
                                                            sweeps.get());
    if (source) {
      aicp_thread = std::thread([&] {
        below_the_vo();
        aicp_loop->run(g_stop);
      });
    }
  }

  std::uint64_t read = 0, skipped = 0, refused = 0, windows = 0, sent = 0, send_full = 0,
                with_prior = 0, withheld = 0;
  std::vector<double> ms;
  std::optional<vo::VisualOdometry> odometry;
  if (source) {
    const vo::SourceInfo& info = source->info();
    vo::VoParams params = cfg.vo;
    if (cfg.depth_noise_from_source) params.depth_noise_k = info.depth_noise_k;
    if (cfg.max_depth_from_source) params.max_feature_depth_m = info.max_depth_m;
    vo::CameraMounting mounting = info.mounting;
    if (cfg.has_mounting) mounting = {cfg.R_base_cam, cfg.t_base_cam};
    odometry.emplace(info.camera, mounting, params);
    if (out) {
      std::fprintf(out.get(),
                   "t_start_ns,t_end_ns,tx,ty,tz,qw,qx,qy,qz,inliers,reprojection_px,sigma_tx,"
                   "sigma_ty,sigma_tz,correction_id\n");
    }
    if (log)
      std::fprintf(log.get(), "capture_ns,outcome,features,matches,inliers,reprojection_px,ms\n");
  }
  std::uint32_t next_id = perception::first_correction_id();
  // Recorded times are moved onto this computer's monotonic clock (a live stream's are on it
  // already).
  std::int64_t offset_ns = 0;
  bool have_offset = false;
  vo::FrameOutcome last_failure = vo::FrameOutcome::kTracked;
  vo::SourceFrame frame;
  while (source && !g_stop.load()) {
    const vo::SourceInfo& info = source->info();
    vo::ReadResult res = vo::ReadResult::kSkipped;
    error.clear();
    try {
      res = source->next(frame, error);
    } catch (const cv::Exception& e) {  // a decoder or SGBM failure on a damaged frame
      error = std::string("OpenCV: ") + e.what();
    }
    if (res == vo::ReadResult::kEnd) {
      if (!error.empty()) std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
      break;
    }
    if (res == vo::ReadResult::kSkipped) {
      ++skipped;
      std::fprintf(stderr, "legato-perception: frame skipped: %s\n", error.c_str());
      continue;
    }
    ++read;
    if (!have_offset) {
      // A live stream is on this clock already, and arrives in real time by itself.
      offset_ns = !info.live && (args.realtime || endpoint)
                      ? recording_clock.offset_for(frame.capture_ns)
                      : 0;
      have_offset = true;
    }
    if (args.realtime && !info.live) {
      const std::int64_t due = frame.capture_ns + offset_ns;
      const std::int64_t now = monotonic_ns();
      if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
    }
    vo::BasePosePrior prior;
    bool has_prior = false;
    if (endpoint) {
      // The state at the capture time arrives a few ms after it (legato's tick, the stream's
      // 5 ms period, the network): wait for it, at most one state gap.
      const std::int64_t capture = frame.capture_ns + offset_ns;
      const std::int64_t give_up = monotonic_ns() + perception::StatePriorBuffer::kMaxGapNs;
      while (states.latest_ns() < capture && monotonic_ns() < give_up && !g_stop.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      has_prior = states.pose_at(capture, prior);
    }
    with_prior += has_prior ? 1 : 0;
    std::optional<vo::VoMeasurement> m;
    const auto t0 = std::chrono::steady_clock::now();
    vo::FrameReport r;
    try {
      r = odometry->process(frame.capture_ns, frame.grey, frame.depth, has_prior ? &prior : nullptr,
                            m);
    } catch (const cv::Exception& e) {  // not expected: the VO checks its input first
      ++refused;
      std::fprintf(stderr, "legato-perception: frame %s refused: OpenCV: %s\n", frame.name.c_str(),
                   e.what());
      continue;
    }
    const double frame_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ms.push_back(frame_ms);
    if (r.outcome == vo::FrameOutcome::kBadInput) {
      ++refused;
      std::fprintf(stderr, "legato-perception: frame %s refused: %s\n", frame.name.c_str(),
                   describe_bad_frame(frame, info.camera).c_str());
    }
    // Failures (paper Fig. 3: dark, blurred, no depth, too few inliers) are reported when they
    // begin: no window is sent until tracking has started again.
    if (vo::is_failure(r.outcome) && r.outcome != last_failure) {
      std::fprintf(stderr,
                   "legato-perception: frame %s: VO failed (%s: mean grey %.0f, depth on %.0f %% "
                   "of the image, %d inliers); nothing is sent until it tracks again\n",
                   frame.name.c_str(), vo::outcome_name(r.outcome), r.quality.mean_grey,
                   100.0 * r.quality.depth_fraction, r.inliers);
    }
    if (r.outcome != vo::FrameOutcome::kBadInput)
      last_failure = vo::is_failure(r.outcome) ? r.outcome : vo::FrameOutcome::kTracked;
    if (log) {
      std::fprintf(log.get(), "%lld,%s,%d,%d,%d,%.3f,%.2f\n",
                   static_cast<long long>(frame.capture_ns), vo::outcome_name(r.outcome),
                   r.features, r.matches, r.inliers, r.reprojection_px, frame_ms);
    }
    if (!m) continue;
    ++windows;
    const std::uint32_t id = next_id++;
    const std::int64_t running_since = endpoint ? states.running_since_ns() : 0;
    if (endpoint && (running_since == 0 || m->t_start_ns + offset_ns < running_since)) {
      // legato's history does not reach back to the window's start: it would refuse it.
      ++withheld;
      std::fprintf(stderr,
                   "legato-perception: window %u not sent: it begins before legato's estimator "
                   "was running\n",
                   id);
    } else if (endpoint) {
      if (send(wire::Message{perception::to_vo_motion(*m, id, offset_ns)}))
        ++sent;
      else
        ++send_full;
    }
    if (out) {
      std::fprintf(out.get(),
                   "%lld,%lld,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f,%d,%.3f,%.6f,%.6f,%.6f,%u\n",
                   static_cast<long long>(m->t_start_ns), static_cast<long long>(m->t_end_ns),
                   m->translation.x(), m->translation.y(), m->translation.z(), m->rotation.w(),
                   m->rotation.x(), m->rotation.y(), m->rotation.z(), m->inliers,
                   m->reprojection_px, std::sqrt(m->covariance(0, 0)),
                   std::sqrt(m->covariance(1, 1)), std::sqrt(m->covariance(2, 2)), id);
    }
  }
  if (aicp_thread.joinable()) {
    aicp_thread.join();
  } else if (aicp_loop) {
    aicp_loop->run(g_stop);
  }
  if (endpoint) {
    // Let the last corrections be acknowledged (the link resends for up to resend_timeout).
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration<double>(cfg.link.resend_timeout_s + 0.2);
    while (endpoint->corrections_in_flight() > 0 && std::chrono::steady_clock::now() < until &&
           !g_stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    endpoint->stop();
  }

  // Summary.
  if (source) {
    const vo::VoCounters& c = odometry->counters();
    std::printf("frames read %llu, skipped %llu (unreadable), refused %llu (bad input)\n",
                static_cast<unsigned long long>(read), static_cast<unsigned long long>(skipped),
                static_cast<unsigned long long>(refused));
    if (source->info().live) {
      std::printf(
          "frames dropped %llu (a newer frame was waiting: the VO fell behind the stream)\n",
          static_cast<unsigned long long>(source->dropped()));
    }
    std::printf("vo: windows %llu, key frames %llu, resets %llu\n",
                static_cast<unsigned long long>(windows),
                static_cast<unsigned long long>(c.keyframes),
                static_cast<unsigned long long>(c.resets));
    for (std::size_t i = 0; i < vo::kFrameOutcomeCount; ++i) {
      if (c.outcomes[i] != 0)
        std::printf("vo outcome %s %llu\n", vo::outcome_name(static_cast<vo::FrameOutcome>(i)),
                    static_cast<unsigned long long>(c.outcomes[i]));
    }
    if (!ms.empty()) {
      std::sort(ms.begin(), ms.end());
      std::printf("vo ms per frame: median %.2f, p95 %.2f, max %.2f\n", ms[ms.size() / 2],
                  ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], ms.back());
    }
  }
  if (aicp_loop) aicp_loop->print_summary(stdout);
  if (endpoint) {
    const link::LinkStatistics& s = endpoint->statistics();
    std::printf(
        "link: windows sent %llu, withheld %llu (before legato ran), queue full %llu, "
        "corrections acknowledged %llu, expired %llu, states received %llu, frames with a state "
        "prior %llu\n",
        static_cast<unsigned long long>(sent), static_cast<unsigned long long>(withheld),
        static_cast<unsigned long long>(send_full),
        static_cast<unsigned long long>(s.corrections_acked.load()),
        static_cast<unsigned long long>(s.corrections_expired.load()),
        static_cast<unsigned long long>(states.received()),
        static_cast<unsigned long long>(with_prior));
  }
  return 0;
}
