#include "legato/vo/stereo_depth.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace legato::vo {

StereoDepth::StereoDepth(const StereoCalibration& c, const SgbmSettings& s)
    : calib_(c), settings_(s) {
  const bool no_distortion = cv::norm(c.D0) == 0.0 && cv::norm(c.D1) == 0.0;
  const bool no_rotation = cv::norm(cv::Mat(c.R_10 - cv::Matx33d::eye())) < 1e-9;
  const bool along_x = std::abs(c.t_10[1]) < 1e-9 && std::abs(c.t_10[2]) < 1e-9;
  if (no_distortion && no_rotation && along_x) {
    camera_ = {c.size.width, c.size.height, c.K0(0, 0), c.K0(1, 1), c.K0(0, 2), c.K0(1, 2)};
    baseline_ = std::abs(c.t_10[0]);
  } else {
    cv::Mat R0, R1, P0, P1, Q;
    cv::stereoRectify(cv::Mat(c.K0), cv::Mat(c.D0), cv::Mat(c.K1), cv::Mat(c.D1), c.size,
                      cv::Mat(c.R_10), cv::Mat(c.t_10), R0, R1, P0, P1, Q, cv::CALIB_ZERO_DISPARITY,
                      0.0);
    cv::initUndistortRectifyMap(cv::Mat(c.K0), cv::Mat(c.D0), R0, P0, c.size, CV_32FC1, map0x_,
                                map0y_);
    cv::initUndistortRectifyMap(cv::Mat(c.K1), cv::Mat(c.D1), R1, P1, c.size, CV_32FC1, map1x_,
                                map1y_);
    remap_ = true;
    R0_ = cv::Matx33d(R0);
    camera_ = {c.size.width,        c.size.height,       P0.at<double>(0, 0),
               P0.at<double>(1, 1), P0.at<double>(0, 2), P0.at<double>(1, 2)};
    baseline_ = std::abs(P1.at<double>(0, 3) / P1.at<double>(0, 0));
  }
  const int bs = s.block_size;
  sgbm_ = cv::StereoSGBM::create(0, s.num_disparities, bs, 8 * bs * bs, 32 * bs * bs, 1, 0,
                                 s.uniqueness_ratio, s.speckle_window, s.speckle_range,
                                 cv::StereoSGBM::MODE_SGBM_3WAY);
}

bool StereoDepth::compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& rectified_left,
                          cv::Mat& depth, std::string& error) {
  if (left.empty() || right.empty()) {
    error = "an image of the stereo pair is empty";
    return false;
  }
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) {
    error = "the stereo pair must be 8-bit grey";
    return false;
  }
  if (left.size() != calib_.size || right.size() != calib_.size) {
    error = "stereo pair of " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
            " and " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
            ", calibration for " + std::to_string(calib_.size.width) + "x" +
            std::to_string(calib_.size.height);
    return false;
  }
  if (remap_) {
    cv::remap(left, rectified_left, map0x_, map0y_, cv::INTER_LINEAR);
    cv::remap(right, rect_right_, map1x_, map1y_, cv::INTER_LINEAR);
  } else {
    rectified_left = left.clone();
    rect_right_ = right;
  }
  sgbm_->compute(rectified_left, rect_right_, disparity_);  // CV_16S, 4 fractional bits
  depth.create(disparity_.size(), CV_32FC1);
  const double fb = camera_.fx * baseline_;
  for (int v = 0; v < disparity_.rows; ++v) {
    const std::int16_t* d = disparity_.ptr<std::int16_t>(v);
    float* z = depth.ptr<float>(v);
    for (int u = 0; u < disparity_.cols; ++u) {
      const double disp = d[u] / 16.0;
      z[u] = disp >= settings_.min_disparity_px ? static_cast<float>(fb / disp) : 0.0F;
    }
  }
  return true;
}

}  // namespace legato::vo
