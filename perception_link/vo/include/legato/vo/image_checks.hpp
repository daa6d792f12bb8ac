#pragma once
// Image-level checks of the VO: darkness, blur and missing depth (paper Fig. 3: blur and low light
// make VO fail), and the image-based rotation prior used when no state stream gives one.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "legato/vo/pinhole_camera.hpp"

namespace legato::vo {

struct ImageQuality {
  double mean_grey = 0.0;
  /// Mean |Laplacian| of the half-size image over its mean grey level: light-independent, and it
  /// falls when motion blur smears the texture.
  double sharpness = 0.0;
  double depth_fraction = 0.0;  // pixels with depth
};

/// half: the level-1 pyramid image; depth: CV_32F of level 0.
ImageQuality measure_image(const cv::Mat& half, const cv::Mat& depth);

/// Rotation R_ref_cur of the camera between two frames from the images alone (for a camera
/// without a state stream): the shift that best aligns the blurred, shrunk images, read as a
/// rotation about the camera's x and y axes (FOVIS's initial rotation estimate plays this role).
/// coarse_ref / coarse_cur: the coarsest pyramid level; camera: level 0.
Eigen::Matrix3d image_rotation_prior(const cv::Mat& coarse_ref, const cv::Mat& coarse_cur,
                                     const PinholeCamera& camera);

}  // namespace legato::vo
