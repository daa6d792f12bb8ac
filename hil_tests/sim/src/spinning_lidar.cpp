// The Hokuyo UTM-30LX-EW on the Multisense SL's spindle (paper §III, §V-C), beam by beam.
#include "legato/sim/spinning_lidar.hpp"

#include <cmath>
#include <cstddef>

namespace legato::sim {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

/// Standard normal by Box-Muller (one value per engine draw; a scan needs only 1081).
double gaussian(std::mt19937_64& rng) {
  const std::uint64_t bits = rng();
  const double u1 = (static_cast<double>(bits >> 32) + 1.0) * 0x1.0p-32;  // (0, 1]
  const double u2 = static_cast<double>(bits & 0xffffffffULL) * 0x1.0p-32;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace

SpinningLidar::SpinningLidar(const SpinningLidarSpec& spec, const World& world)
    : spec_(spec), world_(world), rng_(spec.seed) {}

Vec3 SpinningLidar::beam_direction_base(int beam, double spindle_angle) const {
  const double step = spec_.beams > 1 ? spec_.fov_rad / (spec_.beams - 1) : 0.0;
  const double b = -0.5 * spec_.fov_rad + beam * step;
  // Rx(a) * (cos b, sin b, 0): the scan plane contains the spindle (forward) axis.
  const double cb = std::cos(b), sb = std::sin(b);
  const double ca = std::cos(spindle_angle), sa = std::sin(spindle_angle);
  return {cb, ca * sb, sa * sb};
}

void SpinningLidar::scan(double t_s, std::int64_t start_ns, const BasePoseAt& pose_at,
                         LidarScan& out) {
  const int n = spec_.beams;
  // The Hokuyo's mirror turns once per scan period; the 270 deg field of view is 0.75 of it, so
  // the beams of a scan span 18.75 ms at 40 Hz (17.36 us apart).
  const double sweep_s = (1.0 / spec_.scan_rate_hz) * (spec_.fov_rad / kTwoPi);
  out.beam_period_ns = n > 1 ? std::llround(sweep_s / (n - 1) * 1e9) : 0;
  out.start_time_ns = start_ns + std::llround(t_s * 1e9);
  out.spindle_rate = spec_.spindle_rpm * kTwoPi / 60.0;
  const double a0 = std::fmod(out.spindle_rate * t_s, kTwoPi);
  out.spindle_angle_start = a0 < 0.0 ? a0 + kTwoPi : a0;
  out.ranges.resize(static_cast<std::size_t>(n));

  Mat3 R_w_b;
  Vec3 p_w_b;
  RayHit hit;
  for (int i = 0; i < n; ++i) {
    // Beam times on the integer grid of the scan's message (start + i * beam_period).
    const double dt = static_cast<double>(i) * static_cast<double>(out.beam_period_ns) * 1e-9;
    pose_at(t_s + dt, R_w_b, p_w_b);
    const Vec3 origin = p_w_b + R_w_b * spec_.t_base_spindle;
    const Vec3 dir =
        R_w_b * beam_direction_base(i, out.spindle_angle_start + out.spindle_rate * dt);
    float range = 0.0F;
    if (world_.raycast(origin, dir, spec_.max_range, hit) && hit.distance >= spec_.min_range) {
      double r = hit.distance;
      if (spec_.range_sigma > 0.0) r += spec_.range_sigma * gaussian(rng_);
      if (r >= spec_.min_range && r <= spec_.max_range) range = static_cast<float>(r);
    }
    out.ranges[static_cast<std::size_t>(i)] = range;
  }
}

}  // namespace legato::sim
