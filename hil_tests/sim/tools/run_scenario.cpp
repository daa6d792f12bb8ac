#include "run_scenario.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <stdexcept>

#include "legato/estimator/estimator.hpp"
#include "legato/sim/camera_rig.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/world.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace legato::tools {
namespace {

/// The counter of a failed frame's reason in s (nullptr for an outcome that is no failure).
long* failure_counter(vo::FrameOutcome o, VoRunStatistics& s) {
  using vo::FrameOutcome;
  switch (o) {
    case FrameOutcome::kDark:
      return &s.dark;
    case FrameOutcome::kBlurred:
      return &s.blurred;
    case FrameOutcome::kNoDepth:
      return &s.no_depth;
    case FrameOutcome::kTooFewFeatures:
      return &s.too_few_features;
    case FrameOutcome::kTooFewInliers:
      return &s.too_few_inliers;
    case FrameOutcome::kHighReprojection:
      return &s.high_reprojection;
    default:
      return nullptr;
  }
}

/// A VO window waiting for its arrival tick.
struct InFlight {
  long attach_tick = 0;
  Correction correction;
};

/// One estimator run: its estimator, its VO (IMU-LO-VO) and what is accumulated for the result.
struct Run {
  RunResult result;
  std::unique_ptr<Estimator> est;
  std::unique_ptr<vo::VisualOdometry> vo;
  std::unique_ptr<RunAicp> aicp;
  std::deque<InFlight> in_flight;       // VO windows, in arrival order
  std::deque<InFlight> aicp_in_flight;  // AICP poses, in arrival order
  std::uint32_t next_sequence = 1;
  double sum_v2 = 0.0;
  long running = 0;
  BaseStateEstimate published, previous;
  int measure_ticks = 0;  // > 0: a correction was just attached; its jump is being measured
  double jump = 0.0, sum_jumps = 0.0;
  long jumps = 0;
  double vo_s = 0.0, inliers = 0.0;
};

Correction to_correction(const vo::VoMeasurement& m, std::uint32_t sequence) {
  Correction c;
  c.source = CorrectionSource::kVisualOdometry;
  c.sequence = sequence;
  c.t_start_ns = m.t_start_ns;
  c.t_end_ns = m.t_end_ns;
  c.translation = m.translation;
  c.rotation = m.rotation;
  c.covariance = m.covariance;
  return c;
}

/// A line scan, handed to the AICP runs once the online estimate covers its beams.
struct PendingLine {
  long ready_tick = 0;
  aicp::LineScan line;
};

}  // namespace

bool is_known_config(const std::string& c) {
  return c == "imu-lo" || c == "imu-lo-vo" || c == "imu-lo-aicp" || c == "imu-lo-vo-aicp";
}
bool config_uses_vo(const std::string& c) { return c == "imu-lo-vo" || c == "imu-lo-vo-aicp"; }
bool config_uses_aicp(const std::string& c) { return c == "imu-lo-aicp" || c == "imu-lo-vo-aicp"; }

std::vector<RunResult> run_scenarios(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                                     const std::vector<RunSpec>& specs, const RunOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::World world(scenario.world);
  // One simulator per IMU: the runs of one IMU see the same samples. The base's motion, the
  // legs and the camera do not depend on the IMU profile, so every simulator has the same truth.
  std::vector<std::string> imus;
  for (const RunSpec& s : specs) {
    if (!is_known_config(s.config))
      throw std::runtime_error("unknown configuration '" + s.config +
                               "' (imu-lo, imu-lo-vo, imu-lo-aicp, imu-lo-vo-aicp)");
    bool known = false;
    for (const std::string& i : imus) known = known || i == s.imu;
    if (!known) imus.push_back(s.imu);
  }
  std::vector<std::unique_ptr<sim::RobotSimulator>> sims;
  std::vector<sim::SimulatorSpec> sim_specs;
  for (const std::string& imu : imus) {
    sim::SimulatorSpec s;
    s.motion = scenario.motion;
    s.motion.world = &world;
    s.gait = scenario.gait;
    if (!sim::imu_profile_by_name(imu, s.imu)) throw std::runtime_error("unknown IMU " + imu);
    s.joints = sim::hyq_joint_sensors();
    s.seed = o.seed;
    s.rate_hz = o.rate_hz;
    s.errors = o.errors;
    if (!o.vibration) s.vibration = sim::ImpactVibration::none();
    sim_specs.push_back(s);
    sims.push_back(std::make_unique<sim::RobotSimulator>(cfg.robot, cfg.nominal_q, s));
  }
  const sim::StereoCameraSpec cam_spec =
      sim::camera_spec_for_size(o.camera_width, o.camera_height, o.camera_rate_hz);
  std::unique_ptr<sim::StereoCamera> camera;
  sim::CameraFrame frame;
  // The LIDAR: one for all AICP runs (its ranges depend only on the true motion).
  sim::SpinningLidarSpec lidar_spec;
  lidar_spec.spindle_rpm = scenario.lidar_rpm;
  lidar_spec.seed = o.seed ^ 0x6c6964ULL;
  aicp::LidarGeometry geometry;
  geometry.beams = lidar_spec.beams;
  geometry.fov_rad = lidar_spec.fov_rad;
  geometry.t_base_spindle = lidar_spec.t_base_spindle;
  std::unique_ptr<sim::SpinningLidar> lidar;
  std::deque<PendingLine> lines;
  // AICP tuned to this LIDAR, as config/perception.yaml does for the HIL rig: the success tests'
  // alpha at 1.5 range sigmas (docs/aicp.md). The paper's 1 cm was set for its Hokuyo; at the
  // simulated one's 1 cm sigma (the data sheet's bound) the Q(Omega) of eq. 9 of a correct
  // alignment is 1.0-1.1 cm, and log4 lost its map to the refusals.
  aicp::AicpParams aicp_params;
  aicp_params.alpha_m = kAicpAlphaPerRangeSigma * lidar_spec.range_sigma;

  std::vector<Run> runs(specs.size());
  std::vector<std::size_t> sim_of(specs.size());
  const double duration = o.duration_s > 0.0 ? o.duration_s : scenario.duration_s;
  const long n = std::lround(duration * o.rate_hz);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    for (std::size_t j = 0; j < imus.size(); ++j)
      if (imus[j] == specs[i].imu) sim_of[i] = j;
    const sim::SimulatorSpec& s = sim_specs[sim_of[i]];
    EstimatorParams p = cfg.estimator;
    // The filter is told the noise of the IMU it runs with (as a user sets it from the data
    // sheet).
    p.imu.gyro_noise_density = s.imu.gyro_noise_density;
    p.imu.accel_noise_density = s.imu.accel_noise_density;
    // Offline: unlimited re-filtering budget (the oracle of the bounded RT catch-up).
    p.corrections.max_refilter_steps_per_tick = 1 << 20;
    Run& r = runs[i];
    r.est = std::make_unique<Estimator>(cfg.robot, p);
    r.result.imu = specs[i].imu;
    r.result.config = specs[i].config;
    r.result.estimate.reserve(static_cast<std::size_t>(n / 10 + 1));
    r.result.truth.reserve(static_cast<std::size_t>(n / 10 + 1));
    if (config_uses_aicp(specs[i].config)) {
      if (!lidar) lidar = std::make_unique<sim::SpinningLidar>(lidar_spec, world);
      r.aicp = std::make_unique<RunAicp>(geometry, aicp_params);
    }
    if (config_uses_vo(specs[i].config)) {
      if (!camera) camera = std::make_unique<sim::StereoCamera>(cam_spec, world);
      vo::VoParams vp;
      vp.depth_noise_k = cam_spec.depth_noise_k;
      const vo::PinholeCamera pc{cam_spec.width, cam_spec.height, cam_spec.fx,
                                 cam_spec.fy,    cam_spec.cx,     cam_spec.cy};
      r.vo = std::make_unique<vo::VisualOdometry>(
          pc, vo::CameraMounting{cam_spec.R_base_cam, cam_spec.t_base_cam}, vp);
    }
  }
  const long latency_ticks = std::lround(o.vo_latency_s * o.rate_hz);
  const long aicp_latency_ticks = std::lround(o.aicp_latency_s * o.rate_hz);
  const long lidar_every = std::lround(o.rate_hz / lidar_spec.scan_rate_hz);
  const sim::BaseMotion& motion = sims.front()->motion();
  const sim::BasePoseAt true_pose_at = [&motion](double t, Mat3& R, Vec3& p) {
    const sim::BasePose bp = motion.pose(t);
    R = bp.rotation;
    p = bp.position;
  };
  sim::LidarScan scan;
  std::vector<const aicp::LineScan*> ready_lines;
  long next_frame = 0;
  auto frame_tick = [&](long i) {
    return std::lround(static_cast<double>(i) * o.rate_hz / o.camera_rate_hz);
  };
  double distance = 0.0;
  Vec3 last_true = Vec3::Zero();
  bool have_last = false;
  bool any_running = false;
  for (long k = 0; k < n; ++k) {
    std::vector<const sim::SimSample*> samples(sims.size());
    for (std::size_t j = 0; j < sims.size(); ++j) samples[j] = &sims[j]->step();
    const sim::SimSample& truth_sample = *samples.front();
    const bool render = camera && k == frame_tick(next_frame);
    if (render) {
      ++next_frame;
      sim::render_at_sample(*camera, *sims.front(), cfg.robot, truth_sample.truth,
                            sims.front()->time_s(), frame);
    }
    // A line scan starts every 25 ms; it reaches the AICP runs when its last beam is in the past.
    while (!lines.empty() && lines.front().ready_tick < k) lines.pop_front();
    if (lidar && k % lidar_every == 0) {
      lidar->scan(static_cast<double>(k) / o.rate_hz, sim_specs.front().start_time_ns, true_pose_at,
                  scan);
      lines.push_back({k + lidar_every,
                       aicp::LineScan{scan.start_time_ns, scan.beam_period_ns,
                                      scan.spindle_angle_start, scan.spindle_rate, scan.ranges}});
    }
    ready_lines.clear();
    for (const PendingLine& pl : lines)
      if (pl.ready_tick == k) ready_lines.push_back(&pl.line);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      Run& r = runs[i];
      const sim::SimSample& smp = *samples[sim_of[i]];
      r.previous = r.published;
      r.est->tick(smp.imu, smp.joints, [&](const BaseStateEstimate& e) { r.published = e; });
      // Corrections that arrive by now reach the estimator after this tick.
      auto deliver = [&](std::deque<InFlight>& queue, long& attached, long& refused) {
        while (!queue.empty() && queue.front().attach_tick <= k) {
          const AttachResult a = r.est->attach_correction(queue.front().correction);
          queue.pop_front();
          if (a == AttachResult::kAttached) {
            ++attached;
            r.measure_ticks = 3;
            r.jump = 0.0;
          } else {
            ++refused;
          }
        }
      };
      deliver(r.in_flight, r.result.vo.attached, r.result.vo.refused);
      deliver(r.aicp_in_flight, r.result.aicp.attached, r.result.aicp.refused);
      if (r.published.status != EstimatorStatus::kRunning) continue;
      if (r.aicp) {
        // The state stream as the perception computer receives it; the lines it covers.
        r.aicp->record_state(r.published);
        for (const aicp::LineScan* line : ready_lines) {
          if (std::optional<Correction> c = r.aicp->add_line(*line))
            r.aicp_in_flight.push_back({k + aicp_latency_ticks, *c});
        }
      }
      any_running = true;
      if (r.measure_ticks > 0 && r.previous.status == EstimatorStatus::kRunning) {
        // How far the published position moved beyond what the previous one predicts.
        const Vec3 predicted =
            r.previous.position + r.previous.orientation * r.previous.velocity * (1.0 / o.rate_hz);
        r.jump = std::max(r.jump, (r.published.position - predicted).norm());
        if (--r.measure_ticks == 0) {
          r.sum_jumps += r.jump;
          ++r.jumps;
        }
      }
      if (r.running == 0) {
        const Vec3 e = quat_log(smp.truth.orientation.conjugate() * r.published.orientation);
        r.result.tilt_after_init_deg = std::hypot(e.x(), e.y()) * 180.0 / M_PI;
      }
      ++r.running;
      r.sum_v2 += (r.published.velocity - smp.truth.velocity_base).squaredNorm();
      if (k % 10 == 0) {  // 100 Hz is plenty for 10 s windows and plots
        r.result.estimate.push_back(
            {r.published.time_ns, r.published.position, r.published.orientation});
        r.result.truth.push_back({smp.truth.time_ns, smp.truth.position, smp.truth.orientation});
      }
      if (render && r.vo) {
        // The state stream at the capture time is the VO's prior.
        const vo::BasePosePrior prior{r.published.orientation, r.published.position};
        const cv::Mat grey(frame.height, frame.width, CV_8UC1, frame.grey.data());
        const cv::Mat depth(frame.height, frame.width, CV_32FC1, frame.depth.data());
        std::optional<vo::VoMeasurement> m;
        const auto t0 = std::chrono::steady_clock::now();
        const vo::FrameReport fr = r.vo->process(frame.capture_time_ns, grey, depth, &prior, m);
        r.vo_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++r.result.vo.frames;
        if (fr.outcome == vo::FrameOutcome::kTracked) {
          ++r.result.vo.tracked;
          r.inliers += fr.inliers;
        }
        if (vo::is_failure(fr.outcome)) {
          ++r.result.vo.failed;
          if (long* reason = failure_counter(fr.outcome, r.result.vo)) ++*reason;
        }
        if (m) {
          ++r.result.vo.windows;
          r.result.vo_windows.push_back(
              {m->t_start_ns, m->t_end_ns, m->translation, m->rotation, m->covariance, m->inliers});
          r.in_flight.push_back({k + latency_ticks, to_correction(*m, r.next_sequence++)});
        }
      }
    }
    if (any_running) {
      if (have_last) distance += (truth_sample.truth.position - last_true).norm();
      last_true = truth_sample.truth.position;
      have_last = true;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::vector<RunResult> out;
  for (Run& run : runs) {
    RunResult& r = run.result;
    // The estimator's world starts at the base's first position and heading (its own origin);
    // both worlds are gravity-aligned, so a yaw and a translation from the first running sample
    // express the estimate in the truth's world (an attitude error of the estimate stays one).
    // Eq. 11, the plots and the TUM files then compare poses in one frame; DDT, ATE and RPE do
    // not depend on it.
    Quat dq = Quat::Identity();
    Vec3 dp = Vec3::Zero();
    eval::express_in_truth_world(r.estimate, r.truth, &dq, &dp);
    if (run.aicp) {
      // Each sweep's poses against the truth at its end, in the truth's world as above.
      r.aicp_sweeps = run.aicp->sweeps();
      for (AicpSweepRecord& s : r.aicp_sweeps) {
        const double t = 1e-9 * static_cast<double>(s.end_ns - sim_specs.front().start_time_ns);
        const Vec3 truth = motion.pose(t).position;
        s.reading_error_m = (dq * s.reading_position + dp - truth).norm();
        s.icp_error_m = (dq * s.icp_position() + dp - truth).norm();
      }
    }
    // Each VO window's true motion: the truth's base at its end in its base frame at its start.
    for (VoWindowRecord& w : r.vo_windows) {
      const auto at = [&](std::int64_t ns) {
        return motion.pose(1e-9 * static_cast<double>(ns - sim_specs.front().start_time_ns));
      };
      const sim::BasePose a = at(w.start_ns), b = at(w.end_ns);
      w.true_translation = a.rotation.transpose() * (b.position - a.position);
      w.true_rotation = a.rotation.transpose() * b.rotation;
    }
    r.duration_s = duration;
    r.distance_m = distance;
    r.ddt = eval::drift_per_distance_traveled(r.estimate, r.truth);
    r.ate = eval::absolute_trajectory_error(r.estimate, r.truth);
    r.rpe = eval::relative_pose_error(r.estimate, r.truth, 1.0);
    // Eq. 11 once per full laser sweep: half a spindle revolution (paper §V-C).
    const double sweep_s = 30.0 / scenario.lidar_rpm;
    r.eq11 = eval::pose_errors_eq11(r.estimate, r.truth, sweep_s, eval::Eq11Frame::kFirstSweep);
    r.eq11_truth_world =
        eval::pose_errors_eq11(r.estimate, r.truth, sweep_s, eval::Eq11Frame::kTruthWorld);
    r.velocity_rms =
        run.running > 0 ? std::sqrt(run.sum_v2 / static_cast<double>(run.running)) : 0.0;
    r.counters = run.est->counters();
    r.mount_levelling = run.est->mount_levelling();
    r.wall_s = wall;
    r.correction_magnitude_m = run.jumps > 0 ? run.sum_jumps / static_cast<double>(run.jumps) : 0.0;
    r.vo.pending = static_cast<long>(run.in_flight.size());
    if (run.aicp) {
      const long attached = r.aicp.attached, refused = r.aicp.refused;
      r.aicp = run.aicp->statistics();
      r.aicp.attached = attached;
      r.aicp.refused = refused;
      r.aicp.pending = static_cast<long>(run.aicp_in_flight.size());
    }
    if (r.vo.frames > 0) r.vo.vo_ms_per_frame = 1e3 * run.vo_s / static_cast<double>(r.vo.frames);
    if (r.vo.tracked > 0) r.vo.mean_inliers = run.inliers / static_cast<double>(r.vo.tracked);
    out.push_back(std::move(r));
  }
  return out;
}

RunResult run_scenario(const config::LegatoConfig& cfg, const sim::Scenario& scenario,
                       const std::string& imu, const RunOptions& options) {
  return run_scenarios(cfg, scenario, {RunSpec{imu, "imu-lo"}}, options).front();
}

}  // namespace legato::tools
