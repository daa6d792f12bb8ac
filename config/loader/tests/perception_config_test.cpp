// legato-perception's config file: the shipped example, the defaults, the perception end's
// source id, and mistakes reported with their line and key.
#include "legato/config/perception_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace legato::config {
namespace {

std::string load_error(const std::string& yaml) {
  try {
    load_perception_config_from_string(yaml, "p.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PerceptionConfig, ShippedExampleLoads) {
  const PerceptionConfig c =
      load_perception_config(std::string(LEGATO_SOURCE_DIR "/config/perception.yaml"));
  EXPECT_TRUE(c.link.enabled);
  EXPECT_EQ(c.link.source_id, 2);
  EXPECT_EQ(c.link.bind_port, 17001);
  EXPECT_EQ(c.link.key_file, std::string(LEGATO_SOURCE_DIR "/config/link.key"));
  EXPECT_DOUBLE_EQ(c.vo.window_s, 2.5);
  // AICP's alpha for the simulated Hokuyo (1.5 range sigmas, as legato-sim run); the rest default.
  EXPECT_DOUBLE_EQ(c.aicp.alpha_m, 0.015);
  EXPECT_DOUBLE_EQ(c.aicp.trim_min, aicp::AicpParams{}.trim_min);
  EXPECT_TRUE(c.depth_noise_from_source);
  ASSERT_TRUE(c.has_mounting);
  // The optical axis (camera z) looks forward and 15 deg down in the base frame.
  const Vec3 axis = c.R_base_cam.col(2);
  EXPECT_NEAR(axis.x(), std::cos(15.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(axis.z(), -std::sin(15.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(c.R_base_cam.col(0).y(), -1.0, 1e-12);  // image right = base right
}

TEST(PerceptionConfig, DefaultsWithoutSections) {
  const PerceptionConfig c = load_perception_config_from_string("vo: {}\n", "p.yaml");
  EXPECT_FALSE(c.link.enabled);
  EXPECT_EQ(c.link.source_id, 2);
  EXPECT_EQ(c.vo.target_features, vo::VoParams{}.target_features);
  EXPECT_FALSE(c.has_mounting);
  const PerceptionConfig d =
      load_perception_config_from_string("link: {source_id: 7}\nvo: {depth_noise_k: 0.01}\n", "p");
  EXPECT_EQ(d.link.source_id, 7);
  EXPECT_FALSE(d.depth_noise_from_source);
  EXPECT_DOUBLE_EQ(d.vo.depth_noise_k, 0.01);
  EXPECT_DOUBLE_EQ(c.vo.min_corner_eigen_ratio, vo::VoParams{}.min_corner_eigen_ratio);
  const PerceptionConfig e =
      load_perception_config_from_string("vo: {min_corner_eigen_ratio: 0.25}\n", "p");
  EXPECT_DOUBLE_EQ(e.vo.min_corner_eigen_ratio, 0.25);
  EXPECT_DOUBLE_EQ(c.vo.aperture_eigen_ratio, vo::VoParams{}.aperture_eigen_ratio);
  const PerceptionConfig f =
      load_perception_config_from_string("vo: {aperture_eigen_ratio: 0.2}\n", "p");
  EXPECT_DOUBLE_EQ(f.vo.aperture_eigen_ratio, 0.2);
}

TEST(PerceptionConfig, AicpSectionSetsTheRegistrarsTuning) {
  const PerceptionConfig d = load_perception_config_from_string("vo: {}\n", "p.yaml");
  EXPECT_DOUBLE_EQ(d.aicp.voxel_leaf_m, aicp::AicpParams{}.voxel_leaf_m);
  EXPECT_TRUE(d.aicp.reference_update_on_refusal);
  const PerceptionConfig c = load_perception_config_from_string(
      "aicp:\n  voxel_leaf_m: 0.12\n  alpha_m: 0.015\n  trim_min: 0.3\n"
      "  reference_update_on_refusal: false\n  max_iterations: 30\n"
      "  place_with_odometry: false\n  min_normal_cos: -1\n  partial_alignment: false\n"
      "  weak_direction_sigma_m: 2.5\n  partial_max_disagreement_m: 0.03\n"
      "  overlap_facing_sensor: false\n  kept_references: 0\n  keyframe_spacing_m: 6\n"
      "  return_overlap: 0.6\n  return_hysteresis_m: 2\n  reference_plane_max_variation: 0\n",
      "p.yaml");
  EXPECT_DOUBLE_EQ(d.aicp.reference_plane_max_variation, 0.01);
  EXPECT_DOUBLE_EQ(c.aicp.reference_plane_max_variation, 0.0);
  EXPECT_NE(load_error("aicp:\n  reference_plane_max_variation: 0.5\n")
                .find("p.yaml:2: aicp.reference_plane_max_variation: must be in [0, 1/3]"),
            std::string::npos);
  EXPECT_TRUE(d.aicp.overlap_facing_sensor);
  EXPECT_FALSE(c.aicp.overlap_facing_sensor);
  EXPECT_EQ(d.aicp.kept_references, 8);
  EXPECT_EQ(c.aicp.kept_references, 0);
  EXPECT_DOUBLE_EQ(c.aicp.keyframe_spacing_m, 6.0);
  EXPECT_DOUBLE_EQ(c.aicp.return_overlap, 0.6);
  EXPECT_DOUBLE_EQ(c.aicp.return_hysteresis_m, 2.0);
  EXPECT_NE(load_error("aicp:\n  kept_references: -1\n").find("p.yaml:2: aicp.kept_references"),
            std::string::npos);
  EXPECT_TRUE(d.aicp.partial_alignment);
  EXPECT_FALSE(c.aicp.partial_alignment);
  EXPECT_DOUBLE_EQ(c.aicp.weak_direction_sigma_m, 2.5);
  EXPECT_DOUBLE_EQ(c.aicp.partial_max_disagreement_m, 0.03);
  EXPECT_DOUBLE_EQ(c.aicp.voxel_leaf_m, 0.12);
  EXPECT_DOUBLE_EQ(c.aicp.alpha_m, 0.015);
  EXPECT_DOUBLE_EQ(c.aicp.trim_min, 0.3);
  EXPECT_FALSE(c.aicp.reference_update_on_refusal);
  EXPECT_EQ(c.aicp.max_iterations, 30);
  EXPECT_FALSE(c.aicp.place_with_odometry);
  EXPECT_TRUE(d.aicp.place_with_odometry);
  EXPECT_DOUBLE_EQ(c.aicp.min_normal_cos, -1.0);
  EXPECT_DOUBLE_EQ(d.aicp.min_normal_cos, 0.3);
  EXPECT_NE(load_error("aicp:\n  min_normal_cos: 1.5\n").find("p.yaml:2: aicp.min_normal_cos"),
            std::string::npos);
  const std::string bool_error = load_error("aicp:\n  reference_update_on_refusal: 1\n");
  EXPECT_NE(bool_error.find("p.yaml:2: aicp.reference_update_on_refusal: must be true or false"),
            std::string::npos)
      << bool_error;
  EXPECT_NE(load_error("aicp:\n  min_range_m: 20\n").find("aicp.max_range_m"), std::string::npos);
  EXPECT_NE(load_error("aicp:\n  trim_min: 0.8\n").find("aicp.trim_max"), std::string::npos);
  EXPECT_NE(load_error("aicp:\n  voxel: 0.1\n").find("voxel"), std::string::npos);
}

TEST(PerceptionConfig, MistakesNameTheirLineAndKey) {
  EXPECT_NE(load_error("vo:\n  window_s: 40\n").find("p.yaml:2: vo.window_s: must be in [1, 9] s"),
            std::string::npos)
      << load_error("vo:\n  window_s: 40\n");
  EXPECT_NE(load_error("vo:\n  window_s: 0.5\n").find("vo.window_s"), std::string::npos);
  EXPECT_NE(load_error("vo:\n  min_inliers: 2\n").find("p.yaml:2: vo.min_inliers"),
            std::string::npos);
  EXPECT_NE(load_error("vo:\n  min_inliers: 200\n")
                .find("vo.keyframe_min_inliers: must be at "
                      "least min_inliers"),
            std::string::npos)
      << load_error("vo:\n  min_inliers: 200\n");
  EXPECT_NE(load_error("vo:\n  fast: 3\n").find("p.yaml:2"), std::string::npos);
  EXPECT_NE(load_error("vo:\n  min_corner_eigen_ratio: 1.5\n").find("vo.min_corner_eigen_ratio"),
            std::string::npos)
      << load_error("vo:\n  min_corner_eigen_ratio: 1.5\n");
  EXPECT_NE(load_error("vo:\n  aperture_eigen_ratio: -0.1\n").find("vo.aperture_eigen_ratio"),
            std::string::npos)
      << load_error("vo:\n  aperture_eigen_ratio: -0.1\n");
  EXPECT_NE(load_error("camera_in_base: {xyz: [0, 0]}\n").find("camera_in_base"),
            std::string::npos);
  EXPECT_NE(load_error("link:\n  enabled: true\n").find("link.peer_address"), std::string::npos)
      << load_error("link:\n  enabled: true\n");
  EXPECT_NE(load_error("robot: {}\n").find("unknown"), std::string::npos)
      << load_error("robot: {}\n");
}

}  // namespace
}  // namespace legato::config
