// The VO on the simulated robot of Experiment 1 (paper §VII-A): the lab, trotting forward and
// back at 0.3 m/s, the Multisense head at 10 Hz (512 x 512 here, the 1024 x 1024 optics scaled).
// Drift of the chained VO windows over 10 m of path, and failure detection in a dark and a blur
// phase: no measurement there, and no wrong measurement anywhere. And log2's crawl at the low
// resolution of make demo's logs, where the key frame must outlive a frame; and two frames a
// known step apart in log4's area at that resolution, measured to scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/sim/base_motion.hpp"
#include "legato/sim/camera_rig.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"
#include "legato/sim/world.hpp"
#include "legato/vo/feature_matcher.hpp"
#include "legato/vo/frame_features.hpp"
#include "legato/vo/inlier_clique.hpp"
#include "legato/vo/motion_estimator.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace legato::vo {
namespace {

struct Phase {
  double start_s = 1e9, end_s = -1.0;
  [[nodiscard]] bool contains(double t) const { return t >= start_s && t < end_s; }
  [[nodiscard]] bool overlaps(double a, double b) const { return a < end_s && b > start_s; }
};

struct TruthAt {
  std::int64_t time_ns;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  double path_m;  // path integral of the base up to here
};

struct SequenceResult {
  std::vector<VoMeasurement> measurements;
  std::vector<TruthAt> truth;  // one per frame
  std::vector<FrameReport> reports;
  std::vector<double> frame_t;  // s since the start of the run
  VoCounters counters;
};

/// The camera of a sequence: its image size and frame rate.
struct Camera {
  int size_px = 512;
  double rate_hz = 10.0;
};

/// A scenario (exp1 unless named) for `seconds`, lights out during `dark` (ambient 0.02), and
/// during `blur` the trunk jolts (1.5 rad/s during each exposure, as after mis-timed footsteps)
/// under a 40 ms low-light shutter: motion blur of about 20 px (paper Fig. 3).
SequenceResult run_sequence(double seconds, Phase dark, Phase blur, Camera camera_of = {},
                            const char* scenario = "exp1") {
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  sim::Scenario sc;
  EXPECT_TRUE(
      sim::make_scenario(scenario, sim::standing_height(cfg.robot, cfg.nominal_q), 0.0, sc));
  if (dark.end_s > 0.0)
    sc.world.lighting = {{0.0, 1.0}, {dark.start_s - 2.0, 0.02}, {dark.end_s, 1.0}};
  const sim::World world(sc.world);
  sim::SimulatorSpec s;
  s.motion = sc.motion;
  s.motion.world = &world;
  s.gait = sc.gait;
  sim::imu_profile_by_name("fog", s.imu);
  s.joints = sim::hyq_joint_sensors();
  sim::RobotSimulator robot(cfg.robot, cfg.nominal_q, s);
  sim::StereoCameraSpec spec =
      sim::camera_spec_for_size(camera_of.size_px, camera_of.size_px, camera_of.rate_hz);
  const long frame_every = std::lround(1000.0 / camera_of.rate_hz);
  sim::StereoCamera camera(spec, world);
  sim::StereoCameraSpec long_spec = spec;
  long_spec.exposure_s = 0.04;  // a manual low-light shutter: no auto exposure
  long_spec.auto_exposure.enabled = false;
  long_spec.seed = spec.seed + 1;
  sim::StereoCamera long_camera(long_spec, world);

  PinholeCamera cam{spec.width, spec.height, spec.fx, spec.fy, spec.cx, spec.cy};
  CameraMounting mount{spec.R_base_cam, spec.t_base_cam};
  VoParams params;
  params.depth_noise_k = spec.depth_noise_k;
  VisualOdometry vo(cam, mount, params);

  SequenceResult out;
  sim::CameraFrame frame;
  const long n = std::lround(seconds * 1000.0);
  double path = 0.0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  long next_frame = 0;
  for (long k = 0; k < n; ++k) {
    const sim::SimSample& smp = robot.step();
    if (k > 0) path += (smp.truth.position - last).norm();
    last = smp.truth.position;
    if (k != next_frame * frame_every) continue;
    ++next_frame;
    const double t = robot.time_s();
    const double sign = (next_frame % 2 == 0) ? 1.0 : -1.0;
    if (blur.contains(t)) {
      sim::render_at_sample(long_camera, robot, cfg.robot, smp.truth, t, frame,
                            sign * Eigen::Vector3d(1.2, 0.9, 0.3));
    } else {
      sim::render_at_sample(camera, robot, cfg.robot, smp.truth, t, frame);
    }
    const cv::Mat grey(frame.height, frame.width, CV_8UC1, frame.grey.data());
    const cv::Mat depth(frame.height, frame.width, CV_32FC1, frame.depth.data());
    // The state stream's prior: the gyro-integrated attitude (the truth here) and a position
    // that drifts like leg odometry (3 cm per m of path, upward).
    BasePosePrior prior;
    prior.q_w_b = smp.truth.orientation;
    prior.p_w_b = smp.truth.position + Eigen::Vector3d(0.0, 0.0, 0.03 * path);
    std::optional<VoMeasurement> m;
    out.reports.push_back(vo.process(frame.capture_time_ns, grey, depth, &prior, m));
    out.frame_t.push_back(t);
    out.truth.push_back({smp.truth.time_ns, smp.truth.position, smp.truth.orientation, path});
    if (m) out.measurements.push_back(*m);
  }
  out.counters = vo.counters();
  return out;
}

const TruthAt& truth_at(const SequenceResult& r, std::int64_t t_ns) {
  for (const TruthAt& x : r.truth)
    if (x.time_ns == t_ns) return x;
  ADD_FAILURE() << "no frame at " << t_ns;
  return r.truth.front();
}

/// The true relative motion of the base from a to b, in the base frame at a.
void true_motion(const TruthAt& a, const TruthAt& b, Eigen::Vector3d& t, Eigen::Quaterniond& q) {
  t = a.q.conjugate() * (b.p - a.p);
  q = a.q.conjugate() * b.q;
}

TEST(VoSimulated, Exp1DriftOverTenMetreWindows) {
  const SequenceResult r = run_sequence(52.0, Phase{}, Phase{});
  std::printf("frames %llu, measurements %llu, key frames %llu, resets %llu\n",
              static_cast<unsigned long long>(r.counters.frames),
              static_cast<unsigned long long>(r.counters.measurements),
              static_cast<unsigned long long>(r.counters.keyframes),
              static_cast<unsigned long long>(r.counters.resets));
  double inl = 0.0, rep = 0.0;
  int tracked = 0;
  for (const FrameReport& f : r.reports) {
    if (f.outcome != FrameOutcome::kTracked) continue;
    inl += f.inliers;
    rep += f.reprojection_px;
    ++tracked;
  }
  std::printf("tracked %d, mean inliers %.0f, mean reprojection %.2f px\n", tracked, inl / tracked,
              rep / tracked);
  for (std::size_t i = 0; i < kFrameOutcomeCount; ++i)
    if (r.counters.outcomes[i] != 0)
      std::printf("  %s %llu\n", outcome_name(static_cast<FrameOutcome>(i)),
                  static_cast<unsigned long long>(r.counters.outcomes[i]));
  ASSERT_GE(r.measurements.size(), 15U);
  // Each window against the truth, and its error against its covariance.
  double nees = 0.0;
  for (const VoMeasurement& m : r.measurements) {
    Eigen::Vector3d t;
    Eigen::Quaterniond q;
    true_motion(truth_at(r, m.t_start_ns), truth_at(r, m.t_end_ns), t, q);
    const Eigen::Vector3d e = m.translation - t;
    nees += e.dot(m.covariance.block<3, 3>(0, 0).ldlt().solve(e));
  }
  nees /= static_cast<double>(r.measurements.size());
  std::printf("translation NEES (3-D) %.2f\n", nees);
  // Chains of consecutive windows spanning at least 10 m of path.
  double worst_t = 0.0, worst_r = 0.0;
  int windows = 0;
  for (std::size_t i = 0; i < r.measurements.size(); ++i) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    const TruthAt& a = truth_at(r, r.measurements[i].t_start_ns);
    for (std::size_t j = i; j < r.measurements.size(); ++j) {
      const VoMeasurement& m = r.measurements[j];
      if (j > i && m.t_start_ns != r.measurements[j - 1].t_end_ns) break;  // a gap
      t += q * m.translation;
      q = (q * m.rotation).normalized();
      const TruthAt& b = truth_at(r, m.t_end_ns);
      const double dist = b.path_m - a.path_m;
      if (dist < 10.0) continue;
      Eigen::Vector3d tt;
      Eigen::Quaterniond qt;
      true_motion(a, b, tt, qt);
      const double et = (t - tt).norm() / dist;
      const double er = Eigen::AngleAxisd(qt.conjugate() * q).angle() * 180.0 / M_PI / dist;
      worst_t = std::max(worst_t, et);
      worst_r = std::max(worst_r, er);
      ++windows;
      break;
    }
  }
  std::printf("%d windows of 10 m: worst translation drift %.2f %%, rotation %.4f deg/m\n", windows,
              100.0 * worst_t, worst_r);
  ASSERT_GE(windows, 3);
  EXPECT_LE(worst_t, 0.02);
  EXPECT_LE(worst_r, 0.05);
  EXPECT_LT(nees, 3.0 * 3.0);  // the covariance covers the error (3-D mean NEES 3 if exact)
}

TEST(VoSimulated, KeepsItsKeyFrameOnACrawlAtLowResolution) {
  // log2's crawl (about 3 cm/s) seen by the camera of make demo's logs, 256 x 256 at 5 Hz: ~85
  // inliers a frame, and a few pixels of flow over a 2.6 s window. The old rule replaced the key
  // below 120 inliers, so at every frame (286 key frames of 300): the windows chained steps of a
  // fraction of a pixel, with a median error of 19.5 mm on 7 cm and 8.3 % of the path along
  // the motion. Kept while it tracks, the key spans the window: 25 key frames, 6.4 mm, -5.0 %.
  // With the camera's thin lines averaged over each pixel (docs/simulator.md): 4.7 mm, -0.92 %;
  // with the VO's aperture shaping too (the default): 4.2 mm, -0.72 %.
  const SequenceResult r = run_sequence(60.0, Phase{}, Phase{}, Camera{256, 5.0}, "log2");
  std::printf("frames %llu, measurements %llu, key frames %llu\n",
              static_cast<unsigned long long>(r.counters.frames),
              static_cast<unsigned long long>(r.counters.measurements),
              static_cast<unsigned long long>(r.counters.keyframes));
  ASSERT_GE(r.measurements.size(), 15U);
  EXPECT_LT(r.counters.keyframes, r.counters.frames / 4);
  std::vector<double> errors;
  double along = 0.0, path = 0.0;
  for (const VoMeasurement& m : r.measurements) {
    Eigen::Vector3d t;
    Eigen::Quaterniond q;
    true_motion(truth_at(r, m.t_start_ns), truth_at(r, m.t_end_ns), t, q);
    errors.push_back((m.translation - t).norm());
    if (t.norm() > 1e-6) along += (m.translation - t).dot(t.normalized());
    path += t.norm();
  }
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2),
                   errors.end());
  const double median = errors[errors.size() / 2];
  std::printf("median window error %.1f mm; along the motion %.2f %% of %.2f m\n", 1e3 * median,
              100.0 * along / path, path);
  EXPECT_LT(median, 0.008);
  EXPECT_LT(std::abs(along), 0.025 * path);
}

/// The key-to-current motion the VO measures between two frames of log4's industrial area at
/// 256 x 256, the second taken `step_m` along the base's axis `axis` (0 forward, 1 left) from
/// the first, at 40 poses along the log; the median of measured / true along the step.
double median_step_ratio(int axis, double step_m, double min_corner_eigen_ratio,
                         double aperture_eigen_ratio = 0.0) {
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  sim::Scenario sc;
  EXPECT_TRUE(sim::make_scenario("log4", sim::standing_height(cfg.robot, cfg.nominal_q), 0.0, sc));
  const sim::World world(sc.world);
  sc.motion.world = &world;
  const sim::BaseMotion motion(sc.motion);
  sim::StereoCameraSpec spec = sim::camera_spec_for_size(256, 256, 5.0);
  spec.auto_exposure.enabled = false;
  const PinholeCamera cam{spec.width, spec.height, spec.fx, spec.fy, spec.cx, spec.cy};
  VoParams params;
  params.depth_noise_k = spec.depth_noise_k;
  params.min_corner_eigen_ratio = min_corner_eigen_ratio;
  params.aperture_eigen_ratio = aperture_eigen_ratio;
  std::vector<double> ratios;
  for (int k = 0; k < 40; ++k) {
    const double t = 20.0 + 7.0 * k;
    const sim::BasePose bp = motion.pose(t);
    const Eigen::Matrix3d R_w_cam = bp.rotation * spec.R_base_cam;
    const Eigen::Vector3d p_key = bp.position + bp.rotation * spec.t_base_cam;
    const Eigen::Vector3d p_cur = p_key + step_m * bp.rotation.col(axis);
    sim::StereoCameraSpec spec_cur = spec;
    spec_cur.seed = spec.seed + 1;  // the noise of another frame
    sim::StereoCamera cam_key(spec, world), cam_cur(spec_cur, world);
    sim::CameraFrame fk, fc;
    cam_key.render(R_w_cam, p_key, Eigen::Vector3d::Zero(), t, fk);
    cam_cur.render(R_w_cam, p_cur, Eigen::Vector3d::Zero(), t, fc);
    const cv::Mat gk(256, 256, CV_8UC1, fk.grey.data()), dk(256, 256, CV_32FC1, fk.depth.data());
    const cv::Mat gc(256, 256, CV_8UC1, fc.grey.data()), dc(256, 256, CV_32FC1, fc.depth.data());
    FeatureDetector det(cam, params);
    FrameFeatures key, cur;
    for (int i = 0; i < 6; ++i) det.detect(gk, dk, key);  // the FAST threshold settles
    FeatureDetector det_cur = det;
    det_cur.detect(gc, dc, cur);
    const Eigen::Vector3d t_true = R_w_cam.transpose() * (p_cur - p_key);
    std::vector<FeatureMatch> matches;
    match_features(key, cur, cam, Eigen::Matrix3d::Identity(), t_true, params.search_radius_px,
                   params.max_patch_sad, matches);
    std::vector<CliqueInput> clique_in;
    for (const FeatureMatch& m : matches) clique_in.push_back(clique_input_of(m, key, cur));
    std::vector<Correspondence> corr;
    for (const int i : maximal_consistent_clique(clique_in, params.clique_tolerance_m))
      corr.push_back(correspondence_of(matches[static_cast<std::size_t>(i)], key, cur, cam));
    const MotionEstimate e = estimate_motion(corr, cam, params);
    if (e.ok) ratios.push_back(e.T_ref_cur.t.dot(t_true.normalized()) / t_true.norm());
  }
  EXPECT_GE(ratios.size(), 36U);
  if (ratios.empty()) return 0.0;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2),
                   ratios.end());
  return ratios[ratios.size() / 2];
}

TEST(VoSimulated, MeasuresAStepToScaleAtLowResolution) {
  // Forward, the image moves away from the point ahead: along the walls' mortar and the ramp's
  // rivet rows, which point there too. FAST corners on such an edge cannot be placed along it,
  // and their matches stay behind: with neither the corner test (min_corner_eigen_ratio) nor
  // the aperture shaping (aperture_eigen_ratio) a 2 cm forward step is measured 1.5 % short
  // (median 0.9846). The corner test drops those corners; the shaping keeps them but lets them
  // measure the motion across their edge only.
  const double forward = median_step_ratio(0, 0.02, 0.1);
  const double sideways = median_step_ratio(1, 0.02, 0.1);
  const double forward_shaped = median_step_ratio(0, 0.02, 0.0, 0.1);
  const double sideways_shaped = median_step_ratio(1, 0.02, 0.0, 0.1);
  const double forward_without = median_step_ratio(0, 0.02, 0.0);
  std::printf(
      "measured / true along a 2 cm step: with the corner test forward %.4f, sideways %.4f; "
      "with the aperture shaping forward %.4f, sideways %.4f; with neither forward %.4f\n",
      forward, sideways, forward_shaped, sideways_shaped, forward_without);
  EXPECT_NEAR(forward, 1.0, 0.01);
  EXPECT_NEAR(sideways, 1.0, 0.01);
  EXPECT_NEAR(forward_shaped, 1.0, 0.01);
  EXPECT_NEAR(sideways_shaped, 1.0, 0.01);
  EXPECT_GT(forward, forward_without);
  EXPECT_GT(forward_shaped, forward_without);
}

}  // namespace
}  // namespace legato::vo

namespace legato::vo {
namespace {

TEST(VoSimulated, DarkAndBlurPhasesSendNothingAndNothingWrong) {
  const Phase dark{12.0, 17.0};  // lights dim over the 2 s before
  const Phase blur{22.0, 26.0};
  const SequenceResult r = run_sequence(32.0, dark, blur);
  int dark_frames = 0, dark_failed = 0, blur_frames = 0, blur_failed = 0;
  for (std::size_t i = 0; i < r.reports.size(); ++i) {
    const double t = r.frame_t[i];
    const bool failed = is_failure(r.reports[i].outcome);
    if (dark.contains(t)) {
      ++dark_frames;
      dark_failed += failed ? 1 : 0;
    }
    if (blur.contains(t)) {
      ++blur_frames;
      blur_failed += failed ? 1 : 0;
    }
  }
  std::printf("dark: %d of %d frames failed; blur: %d of %d\n", dark_failed, dark_frames,
              blur_failed, blur_frames);
  for (std::size_t i = 0; i < kFrameOutcomeCount; ++i)
    if (r.counters.outcomes[i] != 0)
      std::printf("  %s %llu\n", outcome_name(static_cast<FrameOutcome>(i)),
                  static_cast<unsigned long long>(r.counters.outcomes[i]));
  EXPECT_EQ(dark_failed, dark_frames);
  EXPECT_EQ(blur_failed, blur_frames);
  int after_dark = 0, after_blur = 0;
  for (const VoMeasurement& m : r.measurements) {
    const double a = 1e-9 * static_cast<double>(m.t_start_ns) - 1.0;  // run time (start at 1 s)
    const double b = 1e-9 * static_cast<double>(m.t_end_ns) - 1.0;
    EXPECT_FALSE(dark.overlaps(a, b)) << "a measurement over the dark phase: " << a << " " << b;
    EXPECT_FALSE(blur.overlaps(a, b)) << "a measurement over the blur phase: " << a << " " << b;
    after_dark += (a >= dark.end_s && b < blur.start_s) ? 1 : 0;
    after_blur += a >= blur.end_s ? 1 : 0;
    // Never a wrong one: within 2 % of the window's path plus 1 cm.
    const TruthAt& ta = truth_at(r, m.t_start_ns);
    const TruthAt& tb = truth_at(r, m.t_end_ns);
    Eigen::Vector3d t;
    Eigen::Quaterniond q;
    true_motion(ta, tb, t, q);
    EXPECT_LT((m.translation - t).norm(), 0.02 * (tb.path_m - ta.path_m) + 0.01)
        << "window " << a << " - " << b;
  }
  // Tracking comes back after each phase.
  EXPECT_GE(after_dark, 1);
  EXPECT_GE(after_blur, 1);
}

}  // namespace
}  // namespace legato::vo
