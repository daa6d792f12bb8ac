#pragma once
// Depth for the VO from a stereo pair, as the Multisense computes it on its FPGA: rectification
// (when the pair is not rectified yet), then semi-global matching (OpenCV StereoSGBM), then
// z = f b / d in the rectified left camera.
#include <opencv2/calib3d.hpp>
#include <opencv2/core/mat.hpp>

#include "legato/vo/pinhole_camera.hpp"

namespace legato::vo {

/// A calibrated stereo pair. x_cam1 = R_10 x_cam0 + t_10 (OpenCV's stereoRectify convention).
struct StereoCalibration {
  cv::Size size;
  cv::Matx33d K0, K1;
  cv::Vec4d D0, D1;  // radial-tangential k1, k2, p1, p2
  cv::Matx33d R_10 = cv::Matx33d::eye();
  cv::Vec3d t_10;
};

struct SgbmSettings {
  int num_disparities = 64;  // multiple of 16
  int block_size = 5;
  int uniqueness_ratio = 10;
  int speckle_window = 100;
  int speckle_range = 2;
  double min_disparity_px = 1.0;  // below: no depth
};

class StereoDepth {
 public:
  /// Rectifies with cv::stereoRectify (zero alpha: only valid pixels), unless the pair is
  /// already rectified (no distortion, R = I, t along x), as KITTI's is.
  StereoDepth(const StereoCalibration& calibration, const SgbmSettings& settings);

  /// left, right: CV_8UC1 of the calibration's size. rectified_left: CV_8UC1; depth: CV_32FC1
  /// in metres along the rectified optical axis, 0 = none. Returns false (and says why) for
  /// images of the wrong type or size.
  bool compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& rectified_left, cv::Mat& depth,
               std::string& error);

  /// The rectified left camera (the one the VO sees).
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }
  [[nodiscard]] double baseline_m() const { return baseline_; }
  /// Rotation from the original left camera into the rectified one (x_rect = R x_cam0).
  [[nodiscard]] const cv::Matx33d& rectifying_rotation() const { return R0_; }

 private:
  StereoCalibration calib_;
  SgbmSettings settings_;
  bool remap_ = false;
  cv::Mat map0x_, map0y_, map1x_, map1y_;
  cv::Matx33d R0_ = cv::Matx33d::eye();
  PinholeCamera camera_;
  double baseline_ = 0.0;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  cv::Mat rect_right_, disparity_;
};

}  // namespace legato::vo
