#pragma once
// legato-perception's config file (docs/config.md, "The perception computer"): its end of the
// link, the VO's tuning, AICP's tuning, and optionally the camera's mounting on the base.
#include <string>

#include "legato/aicp/aicp_params.hpp"
#include "legato/config/load_config.hpp"
#include "legato/estimator/types.hpp"
#include "legato/link/link_config.hpp"
#include "legato/vo/vo_params.hpp"

namespace legato::config {

struct PerceptionConfig {
  std::string source_file;
  link::LinkConfig link;  // source_id 2 unless set (legato's is 1)
  vo::VoParams vo;
  aicp::AicpParams aicp;
  /// vo.depth_noise_k and vo.max_feature_depth_m were not set: take the image source's.
  bool depth_noise_from_source = true;
  bool max_depth_from_source = true;
  /// `camera_in_base` given: the optical frame (x right, y down, z forward) in the base frame;
  /// otherwise the recorded sequence's own (legato and EuRoC layouts) or the identity.
  bool has_mounting = false;
  Mat3 R_base_cam = Mat3::Identity();
  Vec3 t_base_cam = Vec3::Zero();
};

/// Throws ConfigError (file, line, key, message).
PerceptionConfig load_perception_config(const std::string& path);
PerceptionConfig load_perception_config_from_string(const std::string& yaml,
                                                    const std::string& file_name);

}  // namespace legato::config
