#include "legato/vo/visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "legato/vo/inlier_clique.hpp"

namespace legato::vo {

const char* outcome_name(FrameOutcome o) {
  switch (o) {
    case FrameOutcome::kTracked:
      return "tracked";
    case FrameOutcome::kStarted:
      return "started";
    case FrameOutcome::kBadInput:
      return "bad_input";
    case FrameOutcome::kDark:
      return "dark";
    case FrameOutcome::kBlurred:
      return "blurred";
    case FrameOutcome::kNoDepth:
      return "no_depth";
    case FrameOutcome::kTooFewFeatures:
      return "too_few_features";
    case FrameOutcome::kTooFewInliers:
      return "too_few_inliers";
    case FrameOutcome::kHighReprojection:
      return "high_reprojection";
  }
  return "unknown";
}

bool is_failure(FrameOutcome o) {
  return o != FrameOutcome::kTracked && o != FrameOutcome::kStarted && o != FrameOutcome::kBadInput;
}

VisualOdometry::VisualOdometry(const PinholeCamera& camera, const CameraMounting& mounting,
                               const VoParams& params)
    : camera_(camera), mounting_(mounting), params_(params), detector_(camera, params) {}

FrameReport VisualOdometry::fail(FrameReport r) {
  if (have_key_) ++counters_.resets;
  have_key_ = false;
  have_last_ = false;
  have_prev_ = false;
  have_velocity_ = false;  // the motion before the failure says nothing about the next frames
  ++counters_.outcomes[static_cast<std::size_t>(r.outcome)];
  return r;
}

void VisualOdometry::start_key(std::int64_t capture_ns, const BasePosePrior* prior) {
  std::swap(key_, cur_);
  key_ns_ = capture_ns;
  key_prior_ = prior != nullptr ? std::optional<BasePosePrior>(*prior) : std::nullopt;
  key_first_inliers_ = 0;
  ++counters_.keyframes;
}

void VisualOdometry::predict(std::int64_t capture_ns, const BasePosePrior* prior,
                             Eigen::Matrix3d& R, Eigen::Vector3d& t, double& radius,
                             bool& image_prior) {
  image_prior = false;
  radius = params_.search_radius_px;
  if (prior != nullptr && key_prior_) {
    // The state stream's base poses at both capture times through the camera mounting:
    // T_key_cur = (T_w_b(key) T_b_c)^-1 T_w_b(cur) T_b_c.
    const Eigen::Matrix3d Rk = key_prior_->q_w_b.toRotationMatrix() * mounting_.R_base_cam;
    const Eigen::Vector3d pk = key_prior_->q_w_b * mounting_.t_base_cam + key_prior_->p_w_b;
    const Eigen::Matrix3d Rc = prior->q_w_b.toRotationMatrix() * mounting_.R_base_cam;
    const Eigen::Vector3d pc = prior->q_w_b * mounting_.t_base_cam + prior->p_w_b;
    R = Rk.transpose() * Rc;
    t = Rk.transpose() * (pc - pk);
    return;
  }
  // No state stream: constant velocity from the last tracked frames, the rotation from the
  // images.
  image_prior = true;
  R = image_rotation_prior(key_.pyramid.back(), cur_.pyramid.back(), camera_);
  t.setZero();
  if (have_last_ && have_velocity_) {
    const double dt = 1e-9 * static_cast<double>(capture_ns - last_ns_);
    const Eigen::Matrix3d dR = exp_so3(velocity_.tail<3>() * dt);
    t = key_last_.t + key_last_.R * (velocity_.head<3>() * dt);
    R = key_last_.R * dR;
  } else {
    radius = params_.search_radius_no_prior_px;
  }
}

FrameReport VisualOdometry::process(std::int64_t capture_ns, const cv::Mat& grey,
                                    const cv::Mat& depth, const BasePosePrior* prior,
                                    std::optional<VoMeasurement>& measurement) {
  measurement.reset();
  ++counters_.frames;
  FrameReport r;
  if (grey.empty() || depth.empty() || grey.type() != CV_8UC1 || depth.type() != CV_32FC1 ||
      grey.cols != camera_.width || grey.rows != camera_.height || depth.cols != grey.cols ||
      depth.rows != grey.rows || (have_key_ && capture_ns <= key_ns_)) {
    r.outcome = FrameOutcome::kBadInput;  // refused; tracking goes on with the next frame
    ++counters_.outcomes[static_cast<std::size_t>(r.outcome)];
    return r;
  }
  detector_.detect(grey, depth, cur_);
  r.features = static_cast<int>(cur_.features.size());
  r.quality = measure_image(cur_.pyramid.size() > 1 ? cur_.pyramid[1] : cur_.pyramid[0], depth);
  if (r.quality.mean_grey < params_.dark_mean_grey) {
    r.outcome = FrameOutcome::kDark;
    return fail(r);
  }
  if (r.quality.depth_fraction < params_.min_depth_fraction) {
    r.outcome = FrameOutcome::kNoDepth;
    return fail(r);
  }
  if (sharpness_reference_ > 0.0 &&
      r.quality.sharpness < params_.blur_ratio * sharpness_reference_) {
    // Slow adaptation, so that a scene that is truly smoother is accepted after some seconds.
    sharpness_reference_ = 0.99 * sharpness_reference_ + 0.01 * r.quality.sharpness;
    r.outcome = FrameOutcome::kBlurred;
    return fail(r);
  }
  if (r.features < params_.min_inliers) {
    r.outcome = FrameOutcome::kTooFewFeatures;
    return fail(r);
  }
  sharpness_reference_ = sharpness_reference_ > 0.0
                             ? 0.9 * sharpness_reference_ + 0.1 * r.quality.sharpness
                             : r.quality.sharpness;
  if (!have_key_) {
    // (Re)start: this frame is the key, the odometry continues from where it was.
    start_key(capture_ns, prior);
    have_key_ = true;
    odom_key_ = odom_cam_;
    window_start_ns_ = capture_ns;
    start_key_ = UncertainPose{};
    window_min_inliers_ = r.features;
    window_max_reprojection_ = 0.0;
    window_image_prior_ = false;
    // The key is the last frame: the first tracked frame measures the velocity from it.
    have_last_ = true;
    key_last_ = UncertainPose{};
    last_ns_ = capture_ns;
    have_prev_ = false;
    r.outcome = FrameOutcome::kStarted;
    ++counters_.outcomes[static_cast<std::size_t>(r.outcome)];
    return r;
  }

  MotionEstimate e = track_against_key(capture_ns, prior, r);
  if (r.outcome != FrameOutcome::kTracked && have_prev_) {
    // FOVIS: when the key frame no longer tracks, the last tracked frame becomes the key and the
    // frame is tried once more against it.
    promote_previous_to_key();
    r = FrameReport{r.outcome, r.features, 0, 0, 0.0, true, false, r.quality};
    e = track_against_key(capture_ns, prior, r);
  }
  if (r.outcome != FrameOutcome::kTracked) return fail(r);

  // Tracked. Velocity for the next prior (frame to frame, in the camera frame).
  const UncertainPose& key_cur = e.T_ref_cur;
  if (have_last_ && capture_ns > last_ns_) {
    const Eigen::Matrix3d dR = key_last_.R.transpose() * key_cur.R;
    const Eigen::Vector3d dt = key_last_.R.transpose() * (key_cur.t - key_last_.t);
    const double sec = 1e-9 * static_cast<double>(capture_ns - last_ns_);
    const Eigen::AngleAxisd aa(dR);
    velocity_.head<3>() = dt / sec;
    velocity_.tail<3>() = aa.axis() * aa.angle() / sec;
    have_velocity_ = true;
  }
  odom_cam_ = compose(odom_key_, key_cur);
  const UncertainPose start_cur = compose(start_key_, key_cur);
  window_min_inliers_ = std::min(window_min_inliers_, e.inliers);
  window_max_reprojection_ = std::max(window_max_reprojection_, e.mean_reprojection_px);
  window_image_prior_ = window_image_prior_ || r.used_image_rotation_prior;
  const bool window_closes =
      static_cast<double>(capture_ns - window_start_ns_) >= params_.window_s * 1e9;
  // A window closes on a key frame, so that the next one starts from it with no uncertainty of
  // its own (its frames' errors relative to one key are correlated: chaining two windows through
  // a shared key would count that key's error twice, or not at all). Otherwise the key is kept
  // until the inliers fall below a share of those its first tracked frame had: a key replaced
  // at every frame chains motions of a fraction of a pixel, and their errors, which lean one
  // way, add up (docs/visual_odometry.md: 8-15 % of the crawl at 256 x 256).
  if (key_first_inliers_ == 0) key_first_inliers_ = e.inliers;
  const bool new_key =
      window_closes || e.inliers < params_.keyframe_min_inliers ||
      e.inliers < params_.keyframe_inlier_fraction * static_cast<double>(key_first_inliers_);
  if (window_closes) {
    VoMeasurement m = to_measurement(start_cur, capture_ns);
    m.t_start_ns = window_start_ns_;
    m.inliers = window_min_inliers_;
    m.reprojection_px = window_max_reprojection_;
    m.keyframe_changed = new_key;
    m.image_rotation_prior = window_image_prior_;
    measurement = m;
    ++counters_.measurements;
    window_start_ns_ = capture_ns;
    start_key_ = UncertainPose{};  // this frame becomes the key below
    window_min_inliers_ = e.inliers;
    window_max_reprojection_ = 0.0;
    window_image_prior_ = false;
  } else if (new_key) {
    start_key_ = start_cur;
  }
  if (new_key) {
    odom_key_ = odom_cam_;
    start_key(capture_ns, prior);
    have_prev_ = false;
    key_last_ = UncertainPose{};
    r.keyframe_changed = true;
  } else {
    std::swap(prev_, cur_);
    prev_prior_ = prior != nullptr ? std::optional<BasePosePrior>(*prior) : std::nullopt;
    have_prev_ = true;
    key_last_ = key_cur;
  }
  have_last_ = true;
  last_ns_ = capture_ns;
  r.outcome = FrameOutcome::kTracked;
  ++counters_.outcomes[static_cast<std::size_t>(r.outcome)];
  return r;
}

MotionEstimate VisualOdometry::track_against_key(std::int64_t capture_ns,
                                                 const BasePosePrior* prior, FrameReport& r) {
  Eigen::Matrix3d R_prior;
  Eigen::Vector3d t_prior;
  double radius = 0.0;
  predict(capture_ns, prior, R_prior, t_prior, radius, r.used_image_rotation_prior);
  match_features(key_, cur_, camera_, R_prior, t_prior, radius, params_.max_patch_sad, matches_);
  r.matches = static_cast<int>(matches_.size());
  std::vector<CliqueInput> clique_in;
  clique_in.reserve(matches_.size());
  for (const FeatureMatch& m : matches_) clique_in.push_back(clique_input_of(m, key_, cur_));
  const std::vector<int> clique = maximal_consistent_clique(clique_in, params_.clique_tolerance_m);
  if (static_cast<int>(clique.size()) < params_.min_inliers) {
    r.inliers = static_cast<int>(clique.size());
    r.outcome = FrameOutcome::kTooFewInliers;
    return {};
  }
  corr_.clear();
  for (int i : clique)
    corr_.push_back(correspondence_of(matches_[static_cast<std::size_t>(i)], key_, cur_, camera_));
  MotionEstimate e = estimate_motion(corr_, camera_, params_);
  r.inliers = e.inliers;
  r.reprojection_px = e.mean_reprojection_px;
  if (!e.ok || e.inliers < params_.min_inliers) {
    r.outcome = FrameOutcome::kTooFewInliers;
  } else if (e.mean_reprojection_px > params_.max_mean_reprojection_px) {
    r.outcome = FrameOutcome::kHighReprojection;
  } else {
    r.outcome = FrameOutcome::kTracked;
  }
  return e;
}

void VisualOdometry::promote_previous_to_key() {
  // The previous frame's pose in the key is key_last_: the odometry, the window's start-to-key
  // transform and the constant-velocity reference move onto it.
  odom_key_ = compose(odom_key_, key_last_);
  start_key_ = compose(start_key_, key_last_);
  std::swap(key_, prev_);
  key_ns_ = last_ns_;
  key_prior_ = prev_prior_;
  key_last_ = UncertainPose{};
  have_prev_ = false;
  key_first_inliers_ = 0;
  ++counters_.keyframes;
}

VoMeasurement VisualOdometry::to_measurement(const UncertainPose& T_cam,
                                             std::int64_t t_end_ns) const {
  // Eq. 3: T_b_b = T_b_c T_c_c (T_b_c)^-1, then the covariance into the estimator's convention
  // (additive translation in the start frame: dt = R rho).
  const UncertainPose b = conjugate(mounting_.R_base_cam, mounting_.t_base_cam, T_cam);
  VoMeasurement m;
  m.t_end_ns = t_end_ns;
  m.translation = b.t;
  m.rotation = Eigen::Quaterniond(b.R).normalized();
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 0) = b.R;
  m.covariance = J * b.cov * J.transpose();
  m.covariance = 0.5 * (m.covariance + m.covariance.transpose()).eval();
  return m;
}

}  // namespace legato::vo
