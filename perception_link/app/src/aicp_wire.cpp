#include "legato/perception/aicp_wire.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace legato::perception {

wire::AicpPose to_aicp_pose(const aicp::AicpResult& r, std::uint32_t correction_id,
                            std::int64_t offset_ns) {
  wire::AicpPose w;
  w.capture_ns = r.capture_ns + offset_ns;
  w.correction_id = correction_id;
  w.reference_cloud_id = r.reference_id;
  w.overlap = static_cast<float>(r.overlap);
  w.residual_mean_m = static_cast<float>(r.residual_mean_m);
  w.residual_q50_m = static_cast<float>(r.residual_q50_m);
  w.residual_q_overlap_m = static_cast<float>(r.residual_q_overlap_m);
  w.iterations = static_cast<std::uint16_t>(std::clamp(r.iterations, 0, 65535));
  w.status = 0;
  if (r.reference_updated) w.status |= wire::kAicpReferenceUpdated;
  if (r.weak_directions > 0) w.status |= wire::kAicpPartial;
  for (int i = 0; i < 3; ++i) w.position[static_cast<std::size_t>(i)] = r.p_w_b[i];
  const Eigen::Quaterniond q = Eigen::Quaterniond(r.R_w_b).normalized();
  w.rotation = {q.w(), q.x(), q.y(), q.z()};
  for (int row = 0; row < 6; ++row)
    for (int c = row; c < 6; ++c)
      w.covariance[static_cast<std::size_t>(wire::covariance_index(row, c))] =
          0.5 * (r.covariance(row, c) + r.covariance(c, row));
  return w;
}

}  // namespace legato::perception
