#pragma once
// The Hokuyo UTM-30LX-EW on the Multisense SL's spindle (paper §III, §V-C): 40 line scans per
// second of 1081 beams over 270 deg, 0.1-30 m, sigma about 1 cm, the scan plane rotating about the
// forward axis at 5, 10 or 15 RPM. Each beam is cast from the sensor's pose at its own time.
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "legato/sim/world.hpp"

namespace legato::sim {

struct SpinningLidarSpec {
  double scan_rate_hz = 40.0;
  int beams = 1081;
  double fov_rad = 4.71238898038469;  // 270 deg, centred on the scanner's x axis
  double min_range = 0.1, max_range = 30.0;
  double range_sigma = 0.01;  // m
  double spindle_rpm = 10.0;  // 5, 10 or 15 (Table III)
  /// Frames (base: x forward, y left, z up). The spindle frame sits at t_base_spindle with its axes
  /// parallel to the base's; the spindle turns about its x axis, the base's forward axis. The
  /// scanner's x axis (the centre of its 270 deg field of view) lies on the spindle axis, so the
  /// scan plane contains the forward axis and rotates about it, as the Multisense SL spins its
  /// Hokuyo: the 90 deg blind sector faces backwards and half a revolution sweeps a full 3D cloud.
  /// Beam i has the beam angle b = -fov/2 + i fov / (beams - 1); at spindle angle a its direction
  /// in the base frame is Rx(a) * (cos b, sin b, 0). At a = 0 the scan plane is the base's
  /// horizontal plane (b > 0 to the left); a = pi/2 makes it vertical (b > 0 up). The spindle angle
  /// is a(t) = spindle_rate * t of the run time t.
  Vec3 t_base_spindle = Vec3(0.45, 0.0, 0.2);
  std::uint64_t seed = 5;
};

struct LidarScan {
  std::int64_t start_time_ns = 0;    // time of beam 0
  std::int64_t beam_period_ns = 0;   // time between beams
  double spindle_angle_start = 0.0;  // rad, at beam 0
  double spindle_rate = 0.0;         // rad/s
  std::vector<float> ranges;         // metres; 0 = no return
};

/// Pose of the base at a time: rotation world <- base and position of the base in the world.
using BasePoseAt = std::function<void(double t_s, Mat3& R_w_b, Vec3& p_w_b)>;

class SpinningLidar {
 public:
  SpinningLidar(const SpinningLidarSpec& spec, const World& world);

  /// The scan that starts at run time t_s (seconds; the control clock is start_ns + t_s). Beam i
  /// is cast at t_s + i * beam_period from the sensor's pose then (pose_at is called once per
  /// beam, in order): origin p_w_b + R_w_b t_base_spindle, direction R_w_b beam_direction_base.
  /// The mirror turns 360 deg per scan period, so the beams span fov / 2 pi of it (18.75 ms).
  /// A range is the distance plus N(0, range_sigma), 0 outside [min_range, max_range].
  void scan(double t_s, std::int64_t start_ns, const BasePoseAt& pose_at, LidarScan& out);
  /// Direction of beam i at spindle angle a, unit, in the base frame.
  [[nodiscard]] Vec3 beam_direction_base(int beam, double spindle_angle) const;
  [[nodiscard]] const SpinningLidarSpec& spec() const { return spec_; }

 private:
  SpinningLidarSpec spec_;
  const World& world_;
  std::mt19937_64 rng_;
};

}  // namespace legato::sim
