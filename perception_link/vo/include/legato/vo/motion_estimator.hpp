#pragma once
// Camera motion from the inlier matches: absolute orientation of the 3D-3D pairs (Horn /
// Umeyama), then Gauss-Newton on the reprojection error both ways (key points into the current
// image, current points into the key image), each weighted by its pixel noise (longer along an
// edge: the aperture problem) and by its point's depth noise carried into the image, an outlier
// pass, a second refinement, and the covariance from the Gauss-Newton information.
#include <Eigen/Core>
#include <vector>

#include "legato/vo/feature_matcher.hpp"
#include "legato/vo/inlier_clique.hpp"
#include "legato/vo/pinhole_camera.hpp"
#include "legato/vo/se3.hpp"
#include "legato/vo/vo_params.hpp"

namespace legato::vo {

struct Correspondence {
  Eigen::Vector3d p_ref, p_cur;    // camera-frame points of the key and the current frame
  Eigen::Vector2d uv_ref, uv_cur;  // level-0 pixels
  int level = 0;                   // pyramid level of the match (its pixel noise is 2^level)
  double depth_sigma_rel = 0.0;    // relative depth sigma of the key point
  double sigma_z_ref = 0.0, sigma_z_cur = 0.0;  // depth sigmas of the two points (m)
  // The shape of the match's pixel noise: its key corner's (Feature::pixel_shape).
  Eigen::Matrix2d pixel_shape = Eigen::Matrix2d::Identity();
};

/// The correspondence of a match between the key frame's and the current frame's features: the
/// current point back-projected at the match's sub-pixel position with its corner's depth.
Correspondence correspondence_of(const FeatureMatch& m, const FrameFeatures& key,
                                 const FrameFeatures& cur, const PinholeCamera& camera);
/// The same match as the inlier clique sees it: its two 3D points and their combined depth sigma.
CliqueInput clique_input_of(const FeatureMatch& m, const FrameFeatures& key,
                            const FrameFeatures& cur);

struct MotionEstimate {
  bool ok = false;
  UncertainPose T_ref_cur;  // pose of the current camera in the key camera, with covariance
  int inliers = 0;          // after the outlier pass
  double mean_reprojection_px = 0.0;
};

MotionEstimate estimate_motion(const std::vector<Correspondence>& in, const PinholeCamera& camera,
                               const VoParams& params);

}  // namespace legato::vo
