#pragma once
// The VO tracker (paper §V-B): FOVIS-style key-frame tracking of FAST features on the left grey
// image with the depth image, failure detection (Fig. 3), and the N-frame window of eq. 6 carried
// into the base frame by eq. 3. Pure and deterministic: the same frames give the same output.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "legato/vo/feature_matcher.hpp"
#include "legato/vo/frame_features.hpp"
#include "legato/vo/image_checks.hpp"
#include "legato/vo/motion_estimator.hpp"
#include "legato/vo/se3.hpp"

namespace legato::vo {

/// The camera's optical frame in the robot's base frame (T_b_c of eq. 3).
struct CameraMounting {
  Eigen::Matrix3d R_base_cam = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_base_cam = Eigen::Vector3d::Zero();
};

/// The base pose at a frame's capture time, from legato's state stream (its attitude is the
/// gyro-integrated one): the motion prior between key and current frame.
struct BasePosePrior {
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();
};

enum class FrameOutcome : std::uint8_t {
  kTracked = 0,       // matched against the key frame
  kStarted,           // became the first key frame after a start or a reset
  kBadInput,          // wrong type or size, or empty: refused
  kDark,              // mean grey below dark_mean_grey
  kBlurred,           // sharpness far below the recent good frames
  kNoDepth,           // too few pixels with depth
  kTooFewFeatures,    // fewer than min_inliers features with depth
  kTooFewInliers,     // fewer than min_inliers in the clique or after the outlier pass
  kHighReprojection,  // mean reprojection error above max_mean_reprojection_px
};
constexpr std::size_t kFrameOutcomeCount = 9;
const char* outcome_name(FrameOutcome o);
/// True for the outcomes that reset tracking (no measurement, a new key frame next).
bool is_failure(FrameOutcome o);

struct FrameReport {
  FrameOutcome outcome = FrameOutcome::kBadInput;
  int features = 0;
  int matches = 0;
  int inliers = 0;
  double reprojection_px = 0.0;
  bool keyframe_changed = false;
  bool used_image_rotation_prior = false;
  ImageQuality quality;
};

/// One window of eq. 6: the base's relative motion from t_start to t_end, in the base frame at
/// t_start, as the estimator's Correction takes it.
struct VoMeasurement {
  std::int64_t t_start_ns = 0;
  std::int64_t t_end_ns = 0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  /// [translation (additive, base frame at t_start), rotation vector (R_true = R Exp(dtheta))].
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  int inliers = 0;                    // fewest over the window's frames
  double reprojection_px = 0.0;       // largest mean over the window's frames
  bool keyframe_changed = false;      // the window ends on a new key frame
  bool image_rotation_prior = false;  // some frame of the window had no state-stream prior
};

struct VoCounters {
  std::uint64_t frames = 0;
  std::uint64_t measurements = 0;
  std::uint64_t keyframes = 0;
  std::uint64_t resets = 0;  // tracking lost: a failure after a key frame existed
  std::array<std::uint64_t, kFrameOutcomeCount> outcomes{};
};

class VisualOdometry {
 public:
  VisualOdometry(const PinholeCamera& camera, const CameraMounting& mounting,
                 const VoParams& params);

  /// One frame: grey CV_8UC1 and depth CV_32FC1 (metres, 0 = none) of the camera's size, its
  /// capture time, and the base pose prior at that time when a state stream is present. Sets
  /// `measurement` when this frame closes a window; never when the frame failed.
  FrameReport process(std::int64_t capture_ns, const cv::Mat& grey, const cv::Mat& depth,
                      const BasePosePrior* prior, std::optional<VoMeasurement>& measurement);

  /// The camera's pose in the VO's own odometry frame (the first key frame's camera), for
  /// trajectories; valid while tracking().
  [[nodiscard]] const UncertainPose& odometry_pose() const { return odom_cam_; }
  [[nodiscard]] bool tracking() const { return have_key_; }
  [[nodiscard]] const VoCounters& counters() const { return counters_; }
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }

 private:
  FrameReport fail(FrameReport r);
  void start_key(std::int64_t capture_ns, const BasePosePrior* prior);
  void predict(std::int64_t capture_ns, const BasePosePrior* prior, Eigen::Matrix3d& R,
               Eigen::Vector3d& t, double& radius, bool& image_prior);
  MotionEstimate track_against_key(std::int64_t capture_ns, const BasePosePrior* prior,
                                   FrameReport& r);
  void promote_previous_to_key();
  VoMeasurement to_measurement(const UncertainPose& T_cam, std::int64_t t_end_ns) const;

  PinholeCamera camera_;
  CameraMounting mounting_;
  VoParams params_;
  FeatureDetector detector_;
  FrameFeatures key_, prev_, cur_;  // the key, the last tracked frame, this frame
  std::vector<FeatureMatch> matches_;
  std::vector<Correspondence> corr_;
  bool have_key_ = false;
  std::int64_t key_ns_ = 0;
  std::optional<BasePosePrior> key_prior_, prev_prior_;
  bool have_prev_ = false;     // prev_ is a tracked frame other than the key
  int key_first_inliers_ = 0;  // inliers of the first frame tracked against the key (0: none yet)
  UncertainPose odom_key_, odom_cam_;
  // Constant-velocity prior: the last tracked frame's pose in the key and its time.
  bool have_last_ = false;
  UncertainPose key_last_;
  std::int64_t last_ns_ = 0;
  Eigen::Matrix<double, 6, 1> velocity_ = Eigen::Matrix<double, 6, 1>::Zero();  // per second
  bool have_velocity_ = false;
  // The eq. 6 window: its start time and the start camera -> key camera transform.
  std::int64_t window_start_ns_ = 0;
  UncertainPose start_key_;
  int window_min_inliers_ = 0;
  double window_max_reprojection_ = 0.0;
  bool window_image_prior_ = false;
  double sharpness_reference_ = 0.0;  // running mean over good frames
  VoCounters counters_;
};

}  // namespace legato::vo
