#include "legato/vo/frame_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace legato::vo {

void extract_patch(const cv::Mat& image, int x, int y, std::array<std::int16_t, kPatchArea>& out) {
  int sum = 0;
  for (int r = 0; r < kPatchSize; ++r) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y - kPatchHalf + r) + (x - kPatchHalf);
    for (int c = 0; c < kPatchSize; ++c) {
      const int i = r * kPatchSize + c;
      out[static_cast<std::size_t>(i)] = row[c];
      sum += row[c];
    }
  }
  const auto mean = static_cast<std::int16_t>((sum + kPatchArea / 2) / kPatchArea);
  for (std::int16_t& v : out) v = static_cast<std::int16_t>(v - mean);
}

int patch_sad(const std::array<std::int16_t, kPatchArea>& a,
              const std::array<std::int16_t, kPatchArea>& b) {
  int sad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sad += std::abs(a[i] - b[i]);
  return sad;
}

Eigen::Matrix2d patch_structure_tensor(const cv::Mat& image, int x, int y) {
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (int r = -kPatchHalf; r <= kPatchHalf; ++r) {
    const std::uint8_t* up = image.ptr<std::uint8_t>(y + r - 1);
    const std::uint8_t* row = image.ptr<std::uint8_t>(y + r);
    const std::uint8_t* down = image.ptr<std::uint8_t>(y + r + 1);
    for (int c = x - kPatchHalf; c <= x + kPatchHalf; ++c) {
      const double gx = 0.5 * (row[c + 1] - row[c - 1]);
      const double gy = 0.5 * (down[c] - up[c]);
      sxx += gx * gx;
      syy += gy * gy;
      sxy += gx * gy;
    }
  }
  Eigen::Matrix2d t;
  t << sxx, sxy, sxy, syy;
  return t;
}

namespace {
/// The eigenvalues of a symmetric 2 x 2 matrix, larger first, in closed form.
Eigen::Vector2d eigenvalues(const Eigen::Matrix2d& t) {
  const double half_trace = 0.5 * (t(0, 0) + t(1, 1));
  const double spread =
      std::sqrt(0.25 * (t(0, 0) - t(1, 1)) * (t(0, 0) - t(1, 1)) + t(0, 1) * t(0, 1));
  return {half_trace + spread, half_trace - spread};
}
}  // namespace

double eigen_ratio(const Eigen::Matrix2d& tensor) {
  const Eigen::Vector2d l = eigenvalues(tensor);
  return l.x() > 0.0 ? std::max(0.0, l.y()) / l.x() : 0.0;
}

double corner_eigen_ratio(const cv::Mat& image, int x, int y) {
  return eigen_ratio(patch_structure_tensor(image, x, y));
}

Eigen::Matrix2d aperture_shape(const Eigen::Matrix2d& tensor, double edge_ratio) {
  if (!(edge_ratio > 0.0)) return Eigen::Matrix2d::Identity();
  const Eigen::Vector2d l = eigenvalues(tensor);
  if (!(l.x() > 0.0)) return Eigen::Matrix2d::Identity();  // a flat patch: no direction to prefer
  const double ratio = std::max(0.0, l.y()) / l.x();
  if (ratio >= edge_ratio) return Eigen::Matrix2d::Identity();
  // The variance along the edge over the variance across it, as the tensor predicts for the
  // patch's alignment: the larger over the smaller eigenvalue.
  const double inflation =
      ratio * kMaxApertureInflation > 1.0 ? 1.0 / ratio : kMaxApertureInflation;
  // The weaker eigenvector (along the edge): (t01, l_small - t00), or the axis where t01 is 0.
  Eigen::Vector2d along(tensor(0, 1), l.y() - tensor(0, 0));
  if (!(along.squaredNorm() > 1e-12 * l.x() * l.x())) {
    along = tensor(0, 0) >= tensor(1, 1) ? Eigen::Vector2d::UnitY() : Eigen::Vector2d::UnitX();
  }
  along.normalize();
  return Eigen::Matrix2d::Identity() + (inflation - 1.0) * along * along.transpose();
}

FeatureDetector::FeatureDetector(const PinholeCamera& camera, const VoParams& params)
    : camera_(camera), params_(params), threshold_(params.fast_threshold_initial) {}

bool FeatureDetector::depth_at(const cv::Mat& depth, const Eigen::Vector2d& uv, double& z,
                               double& sigma) const {
  const int u = static_cast<int>(std::lround(uv.x()));
  const int v = static_cast<int>(std::lround(uv.y()));
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return false;
  double sum = 0.0, lo = 1e9, hi = 0.0;
  int n = 0;
  for (int dv = -1; dv <= 1; ++dv) {
    const float* row = depth.ptr<float>(v + dv);
    for (int du = -1; du <= 1; ++du) {
      const float d = row[u + du];
      if (!(d > 0.0F) || !std::isfinite(d)) continue;
      sum += static_cast<double>(d);
      lo = std::min(lo, static_cast<double>(d));
      hi = std::max(hi, static_cast<double>(d));
      ++n;
    }
  }
  if (n < params_.min_depth_samples) return false;
  z = sum / n;
  if (z > params_.max_feature_depth_m) return false;
  const double pixel_sigma = params_.depth_noise_k * z * z;
  // A neighbourhood that straddles an edge of depth: no point (its depth is neither side's).
  if (hi - lo > std::max(0.05 * z, 6.0 * pixel_sigma)) return false;
  sigma = pixel_sigma / std::sqrt(static_cast<double>(n));
  return true;
}

void FeatureDetector::detect(const cv::Mat& grey, const cv::Mat& depth, FrameFeatures& out) {
  const int levels = std::max(1, params_.pyramid_levels);
  out.pyramid.resize(static_cast<std::size_t>(levels));
  out.pyramid[0] = grey.clone();  // the key frame keeps its image: the caller reuses its buffer
  for (int l = 1; l < levels; ++l) {
    cv::pyrDown(out.pyramid[static_cast<std::size_t>(l - 1)],
                out.pyramid[static_cast<std::size_t>(l)]);
  }
  out.features.clear();
  out.corners_detected = 0;
  std::vector<cv::KeyPoint> corners;
  std::vector<int> order;
  for (int l = 0; l < levels; ++l) {
    const cv::Mat& img = out.pyramid[static_cast<std::size_t>(l)];
    corners.clear();
    cv::FAST(img, corners, threshold_, true);
    out.corners_detected += static_cast<int>(corners.size());
    // Bucketing: the strongest corners of each grid cell.
    const int cell = std::max(16, params_.bucket_width_px >> l);
    const int cols = (img.cols + cell - 1) / cell;
    const int rows = (img.rows + cell - 1) / cell;
    std::vector<std::vector<int>> buckets(static_cast<std::size_t>(cols * rows));
    const int margin = kPatchHalf + 2;
    for (int i = 0; i < static_cast<int>(corners.size()); ++i) {
      const cv::KeyPoint& k = corners[static_cast<std::size_t>(i)];
      const int x = static_cast<int>(std::lround(k.pt.x));
      const int y = static_cast<int>(std::lround(k.pt.y));
      if (x < margin || y < margin || x >= img.cols - margin || y >= img.rows - margin) continue;
      const int b = (y / cell) * cols + x / cell;
      buckets[static_cast<std::size_t>(b)].push_back(i);
    }
    const double scale = static_cast<double>(1 << l);
    for (std::vector<int>& b : buckets) {
      std::sort(b.begin(), b.end(), [&](int a, int c) {
        return corners[static_cast<std::size_t>(a)].response >
               corners[static_cast<std::size_t>(c)].response;
      });
      int kept = 0;
      for (int i : b) {
        if (kept >= params_.features_per_bucket) break;
        const cv::KeyPoint& k = corners[static_cast<std::size_t>(i)];
        Feature f;
        f.level = l;
        f.x = static_cast<int>(std::lround(k.pt.x));
        f.y = static_cast<int>(std::lround(k.pt.y));
        if (params_.min_corner_eigen_ratio > 0.0 || params_.aperture_eigen_ratio > 0.0) {
          const Eigen::Matrix2d tensor = patch_structure_tensor(img, f.x, f.y);
          if (eigen_ratio(tensor) < params_.min_corner_eigen_ratio) continue;
          f.pixel_shape = aperture_shape(tensor, params_.aperture_eigen_ratio);
        }
        // cv::pyrDown centres pixel x of level l + 1 on pixel 2x of level l.
        f.uv = Eigen::Vector2d(f.x * scale, f.y * scale);
        double z = 0.0, sigma = 0.0;
        if (!depth_at(depth, f.uv, z, sigma)) continue;
        f.point = camera_.back_project(f.uv.x(), f.uv.y(), z);
        f.depth_sigma = sigma;
        f.response = k.response;
        extract_patch(img, f.x, f.y, f.patch);
        out.features.push_back(f);
        ++kept;
      }
    }
  }
  // Adapt the threshold toward the target count (FOVIS), by at most 25 % (and at least one
  // grey level) a frame.
  const double ratio = static_cast<double>(out.features.size() + 1) /
                       static_cast<double>(std::max(1, params_.target_features));
  int next = static_cast<int>(std::lround(threshold_ * std::clamp(std::sqrt(ratio), 0.8, 1.25)));
  if (ratio > 1.1) next = std::max(next, threshold_ + 1);
  if (ratio < 0.9) next = std::min(next, threshold_ - 1);
  threshold_ = std::clamp(next, params_.fast_threshold_min, params_.fast_threshold_max);
}

}  // namespace legato::vo
