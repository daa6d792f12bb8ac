#include "legato/perception/lidar_aicp_loop.hpp"

#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "legato/aicp/odometry_track.hpp"
#include "legato/perception/aicp_wire.hpp"
#include "legato/perception/vo_wire.hpp"

namespace legato::perception {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Refused lines are reported one by one up to this many, then every this-many-th.
constexpr std::uint64_t kReportedRefusals = 10;

unsigned long long ull(std::uint64_t x) { return static_cast<unsigned long long>(x); }

}  // namespace

LidarAicpLoop::LidarAicpLoop(aicp::LidarDatasetReader& reader, const aicp::AicpParams& params,
                             LidarAicpHooks hooks, std::FILE* csv)
    : reader_(reader),
      accumulator_(reader.info().geometry, params),
      registrar_(reader.info().geometry, params),
      hooks_(std::move(hooks)),
      csv_(csv),
      next_id_(first_correction_id()) {
  if (csv_ != nullptr) {
    std::fprintf(csv_,
                 "capture_ns,outcome,overlap,residual_mean_m,residual_q50_m,residual_q_overlap_m,"
                 "iterations,points,kept,reference_id,reference_updated,correction_m,"
                 "correction_deg,x,y,z,qw,qx,qy,qz,ms,correction_id,weak_directions,"
                 "reference_returned,became_keyframe\n");
  }
}

void LidarAicpLoop::wait_for_pose(std::int64_t t_ns, const std::atomic<bool>& stop) const {
  if (!hooks_.covered_until || in_outage_) return;  // in an outage each line is tried at once
  const std::int64_t give_up = monotonic_ns() + kStateWaitNs;
  while (hooks_.covered_until() < t_ns && monotonic_ns() < give_up && !stop.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void LidarAicpLoop::run(const std::atomic<bool>& stop) {
  aicp::LineScan line;
  std::string error, why;
  const bool live = reader_.info().live;
  std::int64_t outage_start_ns = 0;
  while (!stop.load()) {
    error.clear();
    if (reader_.next(line, error) == aicp::LidarRead::kEnd) {
      if (!error.empty()) std::fprintf(stderr, "legato-perception: %s\n", error.c_str());
      break;
    }
    ++counters_.lines;
    const std::int64_t offset = hooks_.offset_for ? hooks_.offset_for(line.start_ns) : 0;
    line.start_ns += offset;
    const std::int64_t end_ns =
        line.start_ns + line.beam_period_ns * static_cast<std::int64_t>(
                                                  std::max<std::size_t>(line.ranges.size(), 1) - 1);
    if (hooks_.realtime && !live) {
      const std::int64_t now = monotonic_ns();
      if (end_ns > now) std::this_thread::sleep_for(std::chrono::nanoseconds(end_ns - now));
    }
    wait_for_pose(end_ns, stop);
    why.clear();
    const aicp::LineResult r = accumulator_.add(line, hooks_.pose_at, why);
    if (r == aicp::LineResult::kNoPose) {
      if (!in_outage_) {
        in_outage_ = true;
        outage_start_ns = line.start_ns;
        ++counters_.pose_outages;
        std::fprintf(stderr,
                     "legato-perception: LIDAR line %llu: %s (%s); lines are dropped until the "
                     "poses cover them again\n",
                     ull(reader_.lines_read()), why.c_str(),
                     hooks_.covered_until ? "legato's state stream has stopped, or not started"
                                          : "the pose file does not cover this time");
      }
      ++outage_lines_;
      continue;
    }
    if (in_outage_) {
      std::fprintf(stderr,
                   "legato-perception: base poses again from LIDAR line %llu, after %llu lines "
                   "(%.1f s) without\n",
                   ull(reader_.lines_read()), ull(outage_lines_),
                   static_cast<double>(line.start_ns - outage_start_ns) * 1e-9);
      in_outage_ = false;
      outage_lines_ = 0;
    }
    if (r == aicp::LineResult::kRefused) {
      const std::uint64_t n = accumulator_.counters().lines_refused;
      if (n <= kReportedRefusals || n % kReportedRefusals == 0)
        std::fprintf(stderr, "legato-perception: LIDAR line %llu refused (%llu so far): %s\n",
                     ull(reader_.lines_read()), ull(n), why.c_str());
      continue;
    }
    if (r == aicp::LineResult::kCompleted) process_sweep();
  }
}

void LidarAicpLoop::process_sweep() {
  ++counters_.sweeps;
  aicp::Reading reading = accumulator_.take();
  if (hooks_.world_offset_at) {
    Vec3 offset;
    if (!hooks_.world_offset_at(reading.end_ns, offset)) {
      std::fprintf(stderr,
                   "legato-perception: sweep %llu not aligned: no published pose at its end\n",
                   ull(counters_.sweeps));
      return;
    }
    aicp::translate(reading, offset);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const aicp::AicpResult res = registrar_.process(reading);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++counters_.outcomes[static_cast<std::size_t>(res.outcome)];
  if (res.reference_returned) {
    ++counters_.returns;
  } else if (res.reference_updated) {
    ++counters_.forced_updates;
  }
  if (res.became_keyframe) ++counters_.keyframes;
  const bool tried = res.outcome != aicp::AicpOutcome::kReferenceSet &&
                     res.outcome != aicp::AicpOutcome::kReferenceReset &&
                     res.outcome != aicp::AicpOutcome::kTooFewPoints &&
                     res.outcome != aicp::AicpOutcome::kInvalidInput;
  if (tried) {
    ms_.push_back(ms);
    sum_overlap_ += res.overlap;
    sum_iterations_ += res.iterations;
  }
  const bool aligned = res.outcome == aicp::AicpOutcome::kAligned;
  double correction_m = 0.0, correction_deg = 0.0;
  std::uint32_t id = 0;
  if (aligned) {
    if (res.weak_directions > 0) ++counters_.partial;
    correction_m = (res.p_w_b - reading.p_w_b).norm();
    correction_deg =
        Eigen::AngleAxisd(reading.R_w_b.transpose() * res.R_w_b).angle() * 180.0 / std::numbers::pi;
    sum_correction_m_ += correction_m;
    id = next_id_++;
    if (hooks_.send) {
      // The lines were moved onto this computer's clock already.
      if (hooks_.send(to_aicp_pose(res, id, 0))) {
        ++counters_.sent;
        latency_ms_.push_back(static_cast<double>(monotonic_ns() - res.capture_ns) * 1e-6);
      } else {
        ++counters_.send_full;
      }
    }
  } else if (tried || res.outcome == aicp::AicpOutcome::kTooFewPoints ||
             res.outcome == aicp::AicpOutcome::kInvalidInput) {
    std::fprintf(stderr,
                 "legato-perception: sweep %llu (%d lines, %d points) not sent: %s (overlap "
                 "%.2f, residual mean %.4f / median %.4f / Q(overlap) %.4f m, %d iterations)\n",
                 ull(counters_.sweeps), reading.lines, res.points, aicp::outcome_name(res.outcome),
                 res.overlap, res.residual_mean_m, res.residual_q50_m, res.residual_q_overlap_m,
                 res.iterations);
  }
  if (csv_ != nullptr) {
    // The aligned pose, or the state stream's for a sweep not aligned.
    const Mat3& R = aligned ? res.R_w_b : reading.R_w_b;
    const Vec3& p = aligned ? res.p_w_b : reading.p_w_b;
    const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
    std::fprintf(csv_,
                 "%lld,%s,%.4f,%.5f,%.5f,%.5f,%d,%d,%d,%u,%d,%.4f,%.4f,%.6f,%.6f,%.6f,%.9f,%.9f,"
                 "%.9f,%.9f,%.2f,%u,%d,%d,%d\n",
                 static_cast<long long>(res.capture_ns), aicp::outcome_name(res.outcome),
                 res.overlap, res.residual_mean_m, res.residual_q50_m, res.residual_q_overlap_m,
                 res.iterations, res.points, res.kept, res.reference_id,
                 res.reference_updated ? 1 : 0, correction_m, correction_deg, p.x(), p.y(), p.z(),
                 q.w(), q.x(), q.y(), q.z(), ms, id, res.weak_directions,
                 res.reference_returned ? 1 : 0, res.became_keyframe ? 1 : 0);
    std::fflush(csv_);
  }
}

void LidarAicpLoop::print_summary(std::FILE* out) const {
  const aicp::AccumulatorCounters& a = accumulator_.counters();
  std::fprintf(out,
               "lidar: lines read %llu, refused %llu, without a base pose %llu (%llu outages), "
               "beams out of range %llu, not finite %llu\n",
               ull(counters_.lines), ull(a.lines_refused), ull(a.lines_without_pose),
               ull(counters_.pose_outages), ull(a.beams_out_of_range), ull(a.beams_not_finite));
  auto n = [this](aicp::AicpOutcome o) {
    return ull(counters_.outcomes[static_cast<std::size_t>(o)]);
  };
  std::fprintf(
      out,
      "aicp: sweeps %llu, aligned %llu, reference set %llu, reference reset %llu, "
      "refused: residual too high %llu, degenerate %llu, no matches %llu, too few points "
      "%llu, invalid %llu; forced reference updates %llu; keyframes %llu; returns to a kept "
      "reference %llu; partial alignments %llu\n",
      ull(counters_.sweeps), n(aicp::AicpOutcome::kAligned), n(aicp::AicpOutcome::kReferenceSet),
      n(aicp::AicpOutcome::kReferenceReset), n(aicp::AicpOutcome::kResidualTooHigh),
      n(aicp::AicpOutcome::kDegenerate), n(aicp::AicpOutcome::kNoMatches),
      n(aicp::AicpOutcome::kTooFewPoints), n(aicp::AicpOutcome::kInvalidInput),
      ull(counters_.forced_updates), ull(counters_.keyframes), ull(counters_.returns),
      ull(counters_.partial));
  if (!ms_.empty()) {
    std::vector<double> s = ms_;
    std::sort(s.begin(), s.end());
    const auto tried = static_cast<double>(s.size());
    const std::uint64_t aligned = counters_.outcomes[0];
    std::fprintf(out,
                 "aicp ms per alignment: median %.1f, p95 %.1f, max %.1f; mean overlap %.2f, "
                 "mean iterations %.1f, mean correction %.3f m\n",
                 s[s.size() / 2], s[std::min(s.size() - 1, s.size() * 95 / 100)], s.back(),
                 sum_overlap_ / tried, sum_iterations_ / tried,
                 aligned > 0 ? sum_correction_m_ / static_cast<double>(aligned) : 0.0);
  }
  if (hooks_.send) {
    std::fprintf(out, "link: AICP poses sent %llu, queue full %llu\n", ull(counters_.sent),
                 ull(counters_.send_full));
    if (!latency_ms_.empty()) {
      std::vector<double> l = latency_ms_;
      std::sort(l.begin(), l.end());
      std::fprintf(out,
                   "aicp latency from the sweep's end to its send: median %.0f ms, max %.0f ms\n",
                   l[l.size() / 2], l.back());
    }
  }
}

}  // namespace legato::perception
