#pragma once
// The front end of the VO: what one image becomes. A 3-level pyramid, FAST corners with an
// adaptive threshold, bucketed over a grid, each with a 9 x 9 patch descriptor and a 3D point
// from the depth image.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "legato/vo/pinhole_camera.hpp"
#include "legato/vo/vo_params.hpp"

namespace legato::vo {

constexpr int kPatchSize = 9;
constexpr int kPatchArea = kPatchSize * kPatchSize;
constexpr int kPatchHalf = kPatchSize / 2;

struct Feature {
  int level = 0;
  int x = 0, y = 0;          // integer corner in the level's image
  Eigen::Vector2d uv;        // the same corner in level-0 pixels
  Eigen::Vector3d point;     // camera frame, from the depth image
  double depth_sigma = 0.0;  // m, 1 sigma of point.z()
  float response = 0.0F;     // FAST score
  // The shape of the corner's pixel noise, from its patch's structure tensor (aperture_shape):
  // the identity for a corner, longer along an edge.
  Eigen::Matrix2d pixel_shape = Eigen::Matrix2d::Identity();
  std::array<std::int16_t, kPatchArea> patch{};  // grey minus the patch mean
};

struct FrameFeatures {
  std::vector<cv::Mat> pyramid;  // CV_8U, level 0 = the input
  std::vector<Feature> features;
  int corners_detected = 0;  // before depth and bucketing
};

/// Patch descriptor of the level image at (x, y): 9 x 9 grey levels minus their mean. The caller
/// keeps (x, y) at least kPatchHalf from the border.
void extract_patch(const cv::Mat& image, int x, int y, std::array<std::int16_t, kPatchArea>& out);
/// The gradient structure tensor of the 9 x 9 patch at (x, y): the sum of g g^T over its pixels,
/// g from central differences. The caller keeps (x, y) at least kPatchHalf + 1 from the border.
Eigen::Matrix2d patch_structure_tensor(const cv::Mat& image, int x, int y);
/// The smaller over the larger eigenvalue of a structure tensor: near 0 on an edge (a match slides
/// along it), 1 where the texture is the same in every direction.
double eigen_ratio(const Eigen::Matrix2d& tensor);
/// The same for the patch at (x, y).
double corner_eigen_ratio(const cv::Mat& image, int x, int y);
/// How a match's pixel noise is shaped by its patch (the aperture problem): the identity where the
/// tensor's eigen ratio reaches `edge_ratio`; below it (an edge), the variance along the weaker
/// eigenvector (along the edge) is 1 / ratio times that across it, as the tensor predicts for
/// the patch's alignment, at most kMaxApertureInflation times. A match on an edge then measures
/// the motion across the edge and hardly along it. `edge_ratio` 0: always the identity.
constexpr double kMaxApertureInflation = 100.0;
Eigen::Matrix2d aperture_shape(const Eigen::Matrix2d& tensor, double edge_ratio);
int patch_sad(const std::array<std::int16_t, kPatchArea>& a,
              const std::array<std::int16_t, kPatchArea>& b);

class FeatureDetector {
 public:
  FeatureDetector(const PinholeCamera& camera, const VoParams& params);
  /// grey CV_8U and depth CV_32F (metres, 0 = none) of the camera's size.
  void detect(const cv::Mat& grey, const cv::Mat& depth, FrameFeatures& out);
  [[nodiscard]] int threshold() const { return threshold_; }

 private:
  bool depth_at(const cv::Mat& depth, const Eigen::Vector2d& uv, double& z, double& sigma) const;

  PinholeCamera camera_;
  VoParams params_;
  int threshold_;
};

}  // namespace legato::vo
