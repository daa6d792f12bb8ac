#include "legato/perception/vo_wire.hpp"

#include <ctime>

namespace legato::perception {

wire::VoMotion to_vo_motion(const vo::VoMeasurement& m, std::uint32_t correction_id,
                            std::int64_t offset_ns) {
  wire::VoMotion w;
  w.t_start_ns = m.t_start_ns + offset_ns;
  w.t_end_ns = m.t_end_ns + offset_ns;
  w.correction_id = correction_id;
  w.inliers = static_cast<std::uint32_t>(m.inliers);
  w.reprojection_error_px = static_cast<float>(m.reprojection_px);
  unsigned status = 0;
  if (m.keyframe_changed) status |= wire::kVoKeyFrameChanged;
  if (m.image_rotation_prior) status |= wire::kVoImageRotationPrior;
  w.status = static_cast<std::uint8_t>(status);
  for (int i = 0; i < 3; ++i) w.translation[static_cast<std::size_t>(i)] = m.translation[i];
  const Eigen::Quaterniond q = m.rotation.normalized();
  w.rotation = {q.w(), q.x(), q.y(), q.z()};
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c)
      w.covariance[static_cast<std::size_t>(wire::covariance_index(r, c))] = m.covariance(r, c);
  return w;
}

std::uint32_t first_correction_id() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint32_t>(ts.tv_sec);
}

}  // namespace legato::perception
