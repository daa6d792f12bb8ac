#include "legato/aicp/lidar_geometry.hpp"

#include <cmath>
#include <numbers>

namespace legato::aicp {

Vec3 LidarGeometry::beam_direction_base(int beam, double spindle_angle) const {
  const double b = -0.5 * fov_rad + fov_rad * beam / static_cast<double>(beams - 1);
  const double cb = std::cos(b), sb = std::sin(b);
  const double ca = std::cos(spindle_angle), sa = std::sin(spindle_angle);
  // Rx(a) (cos b, sin b, 0)
  return {cb, ca * sb, sa * sb};
}

bool LidarGeometry::in_field_of_view(const Vec3& d) const {
  const double blind_half_angle = 0.5 * (2.0 * std::numbers::pi - fov_rad);
  // Angle between d and -x: acos(-d.x / |d|); inside the blind cone when below its half-angle.
  const double n = d.norm();
  if (!(n > 0.0)) return false;
  return -d.x() / n < std::cos(blind_half_angle);
}

}  // namespace legato::aicp
