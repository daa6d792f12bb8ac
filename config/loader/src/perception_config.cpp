#include "legato/config/perception_config.hpp"

#include "document.hpp"
#include "link_section.hpp"
#include "units.hpp"
#include "yaml_reader.hpp"

namespace legato::config {
namespace {

using detail::Bound;
using detail::deg_to_rad;
using detail::MapReader;
using detail::Value;

int whole(const MapReader& m, std::string_view key, int fallback, long long lo, long long hi) {
  const auto v = m.find(key);
  if (!v) return fallback;
  const long long x = v->integer();
  if (x < lo || x > hi)
    v->fail("must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

void read_vo(const MapReader& m, PerceptionConfig& c) {
  vo::VoParams& p = c.vo;
  p.pyramid_levels = whole(m, "pyramid_levels", p.pyramid_levels, 1, 5);
  p.target_features = whole(m, "target_features", p.target_features, 50, 20000);
  p.bucket_width_px = whole(m, "bucket_width_px", p.bucket_width_px, 16, 1024);
  p.features_per_bucket = whole(m, "features_per_bucket", p.features_per_bucket, 1, 1000);
  p.min_corner_eigen_ratio =
      m.number_or("min_corner_eigen_ratio", p.min_corner_eigen_ratio, Bound::kUnitInterval);
  p.aperture_eigen_ratio =
      m.number_or("aperture_eigen_ratio", p.aperture_eigen_ratio, Bound::kUnitInterval);
  c.depth_noise_from_source = !m.has("depth_noise_k");
  p.depth_noise_k = m.number_or("depth_noise_k", p.depth_noise_k, Bound::kNonNegative);
  c.max_depth_from_source = !m.has("max_feature_depth_m");
  p.max_feature_depth_m =
      m.number_or("max_feature_depth_m", p.max_feature_depth_m, Bound::kPositive);
  p.search_radius_px = m.number_or("search_radius_px", p.search_radius_px, Bound::kPositive);
  p.search_radius_no_prior_px =
      m.number_or("search_radius_no_prior_px", p.search_radius_no_prior_px, Bound::kPositive);
  p.clique_tolerance_m = m.number_or("clique_tolerance_m", p.clique_tolerance_m, Bound::kPositive);
  p.outlier_reprojection_px =
      m.number_or("outlier_reprojection_px", p.outlier_reprojection_px, Bound::kPositive);
  p.min_inliers = whole(m, "min_inliers", p.min_inliers, 6, 10000);
  p.max_mean_reprojection_px =
      m.number_or("max_mean_reprojection_px", p.max_mean_reprojection_px, Bound::kPositive);
  p.dark_mean_grey = m.number_or("dark_mean_grey", p.dark_mean_grey, Bound::kNonNegative);
  p.min_depth_fraction =
      m.number_or("min_depth_fraction", p.min_depth_fraction, Bound::kUnitInterval);
  p.blur_ratio = m.number_or("blur_ratio", p.blur_ratio, Bound::kUnitInterval);
  p.keyframe_min_inliers = whole(m, "keyframe_min_inliers", p.keyframe_min_inliers, 6, 10000);
  p.keyframe_inlier_fraction =
      m.number_or("keyframe_inlier_fraction", p.keyframe_inlier_fraction, Bound::kUnitInterval);
  p.window_s = m.number_or("window_s", p.window_s, Bound::kPositive);
  // At least 1 s: correction ids start at the wall clock in seconds, one per window, so that a
  // restarted process begins above every id the previous one used. At most 9 s: a window must
  // fit in legato's history (estimator.history_span_s, 10 s by default) with its latency.
  if (p.window_s < 1.0 || p.window_s > 9.0)
    m.fail_at("window_s",
              "must be in [1, 9] s (at most legato's estimator.history_span_s minus the link "
              "latency)");
  p.min_pixel_sigma = m.number_or("min_pixel_sigma", p.min_pixel_sigma, Bound::kNonNegative);
  p.covariance_inflation =
      m.number_or("covariance_inflation", p.covariance_inflation, Bound::kPositive);
  if (p.keyframe_min_inliers < p.min_inliers)
    m.fail_at("keyframe_min_inliers", "must be at least min_inliers");
}

void read_aicp(const MapReader& m, aicp::AicpParams& p) {
  p.min_range_m = m.number_or("min_range_m", p.min_range_m, Bound::kNonNegative);
  p.max_range_m = m.number_or("max_range_m", p.max_range_m, Bound::kPositive);
  if (p.max_range_m <= p.min_range_m) m.fail_at("max_range_m", "must be above min_range_m");
  p.voxel_leaf_m = m.number_or("voxel_leaf_m", p.voxel_leaf_m, Bound::kPositive);
  if (p.voxel_leaf_m < 0.005 || p.voxel_leaf_m > 2.0)
    m.fail_at("voxel_leaf_m", "must be in [0.005, 2] m");
  p.normal_neighbours = whole(m, "normal_neighbours", p.normal_neighbours, 5, 100);
  p.reference_plane_max_variation = m.number_or(
      "reference_plane_max_variation", p.reference_plane_max_variation, Bound::kNonNegative);
  if (p.reference_plane_max_variation > 1.0 / 3.0)
    m.fail_at("reference_plane_max_variation",
              "must be in [0, 1/3] (a surface variation; 0: the reference's points as measured)");
  p.min_points = whole(m, "min_points", p.min_points, 10, 1000000);
  p.max_reading_points = whole(m, "max_reading_points", p.max_reading_points, 100, 10000000);
  p.max_correspondence_m =
      m.number_or("max_correspondence_m", p.max_correspondence_m, Bound::kPositive);
  p.min_normal_cos = m.number_or("min_normal_cos", p.min_normal_cos, Bound::kAny);
  if (p.min_normal_cos < -1.0 || p.min_normal_cos > 1.0)
    m.fail_at("min_normal_cos", "must be in [-1, 1] (-1: no normal check)");
  p.max_iterations = whole(m, "max_iterations", p.max_iterations, 1, 1000);
  p.converged_translation_m =
      m.number_or("converged_translation_m", p.converged_translation_m, Bound::kPositive);
  p.converged_rotation_rad =
      m.number_or("converged_rotation_rad", p.converged_rotation_rad, Bound::kPositive);
  p.trim_min = m.number_or("trim_min", p.trim_min, Bound::kUnitInterval);
  p.trim_max = m.number_or("trim_max", p.trim_max, Bound::kUnitInterval);
  if (p.trim_min <= 0.0 || p.trim_max < p.trim_min)
    m.fail_at("trim_max", "needs 0 < trim_min <= trim_max <= 1");
  p.alpha_m = m.number_or("alpha_m", p.alpha_m, Bound::kPositive);
  p.min_constraint = m.number_or("min_constraint", p.min_constraint, Bound::kUnitInterval);
  p.partial_alignment = m.boolean_or("partial_alignment", p.partial_alignment);
  p.weak_direction_sigma_m =
      m.number_or("weak_direction_sigma_m", p.weak_direction_sigma_m, Bound::kPositive);
  p.partial_max_correction_m =
      m.number_or("partial_max_correction_m", p.partial_max_correction_m, Bound::kPositive);
  p.partial_max_correction_rad =
      m.number_or("partial_max_correction_rad", p.partial_max_correction_rad, Bound::kPositive);
  p.partial_max_disagreement_m =
      m.number_or("partial_max_disagreement_m", p.partial_max_disagreement_m, Bound::kPositive);
  p.partial_max_disagreement_rad =
      m.number_or("partial_max_disagreement_rad", p.partial_max_disagreement_rad, Bound::kPositive);
  p.overlap_cell_m = m.number_or("overlap_cell_m", p.overlap_cell_m, Bound::kPositive);
  p.overlap_facing_sensor = m.boolean_or("overlap_facing_sensor", p.overlap_facing_sensor);
  p.reference_update_overlap =
      m.number_or("reference_update_overlap", p.reference_update_overlap, Bound::kUnitInterval);
  p.reference_update_on_refusal =
      m.boolean_or("reference_update_on_refusal", p.reference_update_on_refusal);
  p.kept_references = whole(m, "kept_references", p.kept_references, 0, 64);
  p.return_overlap = m.number_or("return_overlap", p.return_overlap, Bound::kUnitInterval);
  p.return_hysteresis_m =
      m.number_or("return_hysteresis_m", p.return_hysteresis_m, Bound::kNonNegative);
  p.keyframe_spacing_m =
      m.number_or("keyframe_spacing_m", p.keyframe_spacing_m, Bound::kNonNegative);
  p.place_with_odometry = m.boolean_or("place_with_odometry", p.place_with_odometry);
  p.covariance_inflation =
      m.number_or("covariance_inflation", p.covariance_inflation, Bound::kPositive);
  p.min_sigma_position_m =
      m.number_or("min_sigma_position_m", p.min_sigma_position_m, Bound::kPositive);
  p.min_sigma_rotation_rad =
      m.number_or("min_sigma_rotation_rad", p.min_sigma_rotation_rad, Bound::kPositive);
}

PerceptionConfig read_perception_document(const YAML::Node& root, const std::string& file) {
  const Value root_value(file, root, "", root.Mark().is_null() ? 1 : root.Mark().line + 1);
  if (!root.IsMap())
    root_value.fail(
        "expected a map with the sections 'link', 'vo', 'aicp' and 'camera_in_base', got " +
        root_value.describe());
  const MapReader top = root_value.map({"link", "vo", "aicp", "camera_in_base"});
  PerceptionConfig c;
  c.source_file = file;
  c.link = detail::read_link_section(top, file);
  const auto link = top.find("link");
  if (!link || !link->node().IsMap() || !link->node()["source_id"]) c.link.source_id = 2;
  read_vo(top.optional_map("vo", {"pyramid_levels",
                                  "target_features",
                                  "bucket_width_px",
                                  "features_per_bucket",
                                  "min_corner_eigen_ratio",
                                  "aperture_eigen_ratio",
                                  "depth_noise_k",
                                  "max_feature_depth_m",
                                  "search_radius_px",
                                  "search_radius_no_prior_px",
                                  "clique_tolerance_m",
                                  "outlier_reprojection_px",
                                  "min_inliers",
                                  "max_mean_reprojection_px",
                                  "dark_mean_grey",
                                  "min_depth_fraction",
                                  "blur_ratio",
                                  "keyframe_min_inliers",
                                  "keyframe_inlier_fraction",
                                  "window_s",
                                  "min_pixel_sigma",
                                  "covariance_inflation"}),
          c);
  read_aicp(top.optional_map("aicp", {"min_range_m",
                                      "max_range_m",
                                      "voxel_leaf_m",
                                      "normal_neighbours",
                                      "reference_plane_max_variation",
                                      "min_points",
                                      "max_reading_points",
                                      "max_correspondence_m",
                                      "min_normal_cos",
                                      "max_iterations",
                                      "converged_translation_m",
                                      "converged_rotation_rad",
                                      "trim_min",
                                      "trim_max",
                                      "alpha_m",
                                      "min_constraint",
                                      "partial_alignment",
                                      "weak_direction_sigma_m",
                                      "partial_max_correction_m",
                                      "partial_max_correction_rad",
                                      "partial_max_disagreement_m",
                                      "partial_max_disagreement_rad",
                                      "overlap_cell_m",
                                      "overlap_facing_sensor",
                                      "reference_update_overlap",
                                      "reference_update_on_refusal",
                                      "kept_references",
                                      "return_overlap",
                                      "return_hysteresis_m",
                                      "keyframe_spacing_m",
                                      "place_with_odometry",
                                      "covariance_inflation",
                                      "min_sigma_position_m",
                                      "min_sigma_rotation_rad"}),
            c.aicp);
  if (auto v = top.find("camera_in_base")) {
    const MapReader pose = v->map({"xyz", "rpy_deg"});
    c.t_base_cam = pose.get("xyz").vec3();
    const Vec3 rpy = pose.get("rpy_deg").vec3();
    c.R_base_cam = rpy_to_matrix(deg_to_rad(rpy.x()), deg_to_rad(rpy.y()), deg_to_rad(rpy.z()));
    c.has_mounting = true;
  }
  return c;
}

}  // namespace

PerceptionConfig load_perception_config_from_string(const std::string& yaml,
                                                    const std::string& file_name) {
  const YAML::Node root = detail::parse_one_document(yaml, file_name);
  try {
    return read_perception_document(root, file_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_name, e.mark.is_null() ? 0 : e.mark.line + 1, "", e.msg);
  }
}

PerceptionConfig load_perception_config(const std::string& path) {
  return load_perception_config_from_string(detail::read_config_text(path), path);
}

}  // namespace legato::config
