#include "legato/vo/image_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "legato/vo/se3.hpp"

namespace legato::vo {

ImageQuality measure_image(const cv::Mat& half, const cv::Mat& depth) {
  ImageQuality q;
  q.mean_grey = cv::mean(half)[0];
  cv::Mat lap;
  cv::Laplacian(half, lap, CV_16S, 1);
  q.sharpness = cv::mean(cv::abs(lap))[0] / std::max(1.0, q.mean_grey);
  long with_depth = 0, total = 0;
  for (int v = 0; v < depth.rows; v += 4) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += 4) {
      ++total;
      if (row[u] > 0.0F && std::isfinite(row[u])) ++with_depth;
    }
  }
  q.depth_fraction = total > 0 ? static_cast<double>(with_depth) / static_cast<double>(total) : 0.0;
  return q;
}

Eigen::Matrix3d image_rotation_prior(const cv::Mat& coarse_ref, const cv::Mat& coarse_cur,
                                     const PinholeCamera& camera) {
  constexpr int kWidth = 80;
  const double shrink = std::min(1.0, static_cast<double>(kWidth) / coarse_ref.cols);
  const cv::Size size(std::max(1, static_cast<int>(std::lround(coarse_ref.cols * shrink))),
                      std::max(1, static_cast<int>(std::lround(coarse_ref.rows * shrink))));
  const int max_shift = std::max(2, size.width / 8);
  // Too small to align (a very wide, short image): no rotation from the images.
  if (size.width <= 2 * max_shift + 4 || size.height <= 2 * max_shift + 4 ||
      coarse_cur.size() != coarse_ref.size())
    return Eigen::Matrix3d::Identity();
  cv::Mat a, b;
  cv::resize(coarse_ref, a, size, 0.0, 0.0, cv::INTER_AREA);
  cv::resize(coarse_cur, b, size, 0.0, 0.0, cv::INTER_AREA);
  cv::GaussianBlur(a, a, cv::Size(5, 5), 1.0);
  cv::GaussianBlur(b, b, cv::Size(5, 5), 1.0);
  const int margin = max_shift;
  double best = std::numeric_limits<double>::max();
  int best_dx = 0, best_dy = 0;
  for (int dy = -max_shift; dy <= max_shift; ++dy) {
    for (int dx = -max_shift; dx <= max_shift; ++dx) {
      // b(p + d) against a(p) over the central region.
      long sum = 0;
      long n = 0;
      for (int y = margin; y < a.rows - margin; ++y) {
        const std::uint8_t* ra = a.ptr<std::uint8_t>(y);
        const std::uint8_t* rb = b.ptr<std::uint8_t>(y + dy);
        for (int x = margin; x < a.cols - margin; ++x) {
          sum += std::abs(static_cast<int>(ra[x]) - static_cast<int>(rb[x + dx]));
          ++n;
        }
      }
      const double cost = n > 0 ? static_cast<double>(sum) / static_cast<double>(n) : best;
      if (cost < best) {
        best = cost;
        best_dx = dx;
        best_dy = dy;
      }
    }
  }
  // Shift in level-0 pixels of the current image relative to the key.
  const double to_level0 = static_cast<double>(camera.width) / a.cols;
  const double dx0 = best_dx * to_level0, dy0 = best_dy * to_level0;
  const double yaw = std::atan(-dx0 / camera.fx);   // about the camera's y axis
  const double pitch = std::atan(dy0 / camera.fy);  // about its x axis
  return exp_so3(Eigen::Vector3d(pitch, yaw, 0.0));
}

}  // namespace legato::vo
