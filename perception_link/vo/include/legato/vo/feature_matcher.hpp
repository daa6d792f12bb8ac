#pragma once
// Matching a key frame's features into the current frame: each key feature is projected with the
// motion prior, compared by patch SAD with the current features of its pyramid level inside a
// window, and only mutual best matches are kept; the match is refined to sub-pixel by a V
// (equiangular fit) through the SAD of the neighbouring positions.
#include <vector>

#include "legato/vo/frame_features.hpp"

namespace legato::vo {

struct FeatureMatch {
  int ref = -1;            // index into the key frame's features
  int cur = -1;            // index into the current frame's features
  Eigen::Vector2d uv_cur;  // refined level-0 position in the current image
  int sad = 0;
};

/// Motion prior T_ref_cur: a point x_cur of the current camera is R x_cur + t in the key's.
void match_features(const FrameFeatures& ref, const FrameFeatures& cur, const PinholeCamera& camera,
                    const Eigen::Matrix3d& R_ref_cur, const Eigen::Vector3d& t_ref_cur,
                    double radius_px, int max_sad, std::vector<FeatureMatch>& out);

}  // namespace legato::vo
