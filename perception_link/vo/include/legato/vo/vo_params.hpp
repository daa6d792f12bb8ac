#pragma once
// Tuning of the visual odometry (docs/visual_odometry.md explains each value).
namespace legato::vo {

struct VoParams {
  // Front end (FOVIS-style): FAST on a 3-level pyramid, bucketed over a grid.
  int pyramid_levels = 3;
  int target_features = 1500;  // per frame over all levels; the FAST threshold adapts toward it
  int fast_threshold_initial = 20;
  int fast_threshold_min = 5;
  int fast_threshold_max = 80;
  int bucket_width_px = 64;  // level-0 pixels; each level uses the same grid on its own image
  int features_per_bucket = 8;
  // A corner whose 9 x 9 patch is an edge cannot be placed along it (the aperture problem): with
  // a ratio above 0, the smaller over the larger eigenvalue of the patch's gradient structure
  // tensor must reach it. Off by default: it also drops the edges across the motion, which
  // measure it well (docs/visual_odometry.md, "The cause: edges along the motion").
  double min_corner_eigen_ratio = 0.0;
  // A match on an edge measures the motion across it only: below this eigenvalue ratio, its pixel
  // variance along the edge is 1 / ratio times that across it (frame_features.hpp,
  // aperture_shape), in the motion's Gauss-Newton. 0: every match the same in every direction
  // (docs/visual_odometry.md, "The aperture shaping").
  double aperture_eigen_ratio = 0.1;
  // Depth at a feature: the mean of its 3 x 3 level-0 neighbourhood (at least min_depth_samples
  // valid), refused where the neighbourhood spans a discontinuity.
  int min_depth_samples = 5;
  double depth_noise_k = 0.0064;  // sigma_z = k z^2 of one depth pixel (sensor's stereo noise)
  double max_feature_depth_m = 15.0;
  // Matching: SAD of 9 x 9 mean-removed patches inside a window around the predicted position.
  double search_radius_px = 24.0;         // level 0, with a motion prior
  double search_radius_no_prior_px = 64;  // level 0, no state stream, no velocity yet
  int max_patch_sad = 81 * 24;            // mean absolute difference of 24 grey levels
  // Inliers: maximal clique of matches whose 3D distances agree.
  double clique_tolerance_m = 0.03;
  // Motion: absolute orientation, then Gauss-Newton on the reprojection error both ways.
  int refine_iterations = 8;
  double outlier_reprojection_px = 2.0;  // level 0, after the first refinement
  // Failure detection (paper Fig. 3): no measurement is sent for such a frame.
  int min_inliers = 25;
  double max_mean_reprojection_px = 1.2;
  double dark_mean_grey = 25.0;      // mean grey level below: too dark
  double min_depth_fraction = 0.05;  // fraction of pixels with depth below: no depth
  double blur_ratio = 0.45;          // sharpness below this fraction of the recent good frames
  // Key frames: replaced when the inliers fall below this many.
  int keyframe_min_inliers = 40;
  double keyframe_inlier_fraction = 0.5;  // ... or below this share of its first tracked frame's
  // The window of paper eq. 6: relative motion over N frames spanning about window_s.
  double window_s = 2.5;
  // Covariance: the reprojection scatter is floored at this (level-0 px, 1 sigma) and the
  // result inflated by this factor (correlations the first-order model ignores).
  double min_pixel_sigma = 0.5;
  double covariance_inflation = 4.0;
};

}  // namespace legato::vo
