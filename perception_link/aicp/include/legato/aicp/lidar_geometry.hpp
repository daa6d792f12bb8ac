#pragma once
// The spinning LIDAR as AICP sees it (paper §III, §V-C): a Hokuyo line scanner (40 Hz, 270 deg
// of beams) on a spindle turning about the base's forward axis, so that half a revolution sweeps
// a 3D cloud. The same geometry as the simulator's (hil_tests/sim/spinning_lidar.hpp) and the
// dataset's lidar section (docs/dataset.md), without depending on either.
#include <cstdint>
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::aicp {

struct LidarGeometry {
  int beams = 1081;
  double fov_rad = 4.71238898038469;  // 270 deg, centred on the spindle axis (base forward)
  Vec3 t_base_spindle = Vec3(0.45, 0.0, 0.2);
  /// Direction of beam i at spindle angle a in the base frame: Rx(a) (cos b, sin b, 0), with
  /// b = -fov/2 + i fov / (beams - 1).
  [[nodiscard]] Vec3 beam_direction_base(int beam, double spindle_angle) const;
  /// Whether a direction in the base frame (unit) lies in the swept field of view: the 90 deg
  /// blind sector of the scanner faces backwards, so over half a revolution it is a cone of
  /// half-angle (2 pi - fov) / 2 about the base's -x axis.
  [[nodiscard]] bool in_field_of_view(const Vec3& direction_base) const;
  /// Where the sensor (the spindle's centre) is in the world when the base is at (R_w_b, p_w_b).
  [[nodiscard]] Vec3 sensor_in_world(const Mat3& R_w_b, const Vec3& p_w_b) const {
    return p_w_b + R_w_b * t_base_spindle;
  }
};

/// One line scan: beam i measured at start_ns + i beam_period_ns, spindle angle
/// spindle_angle_start + spindle_rate i beam_period; ranges in m, 0 = no return.
struct LineScan {
  std::int64_t start_ns = 0;
  std::int64_t beam_period_ns = 0;
  double spindle_angle_start = 0.0;
  double spindle_rate = 0.0;
  std::vector<float> ranges;
};

}  // namespace legato::aicp
