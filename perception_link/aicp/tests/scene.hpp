#pragma once
// Synthetic scenes for the AICP tests: points sampled on planes with noise.
#include <random>

#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp::test {

/// Samples the rectangle origin + u s + v t, s in [0, |u|], t in [0, |v|] (u, v orthogonal) at
/// `spacing` with N(0, noise) along the normal.
inline void sample_plane(Points& out, const Vec3& origin, const Vec3& u, const Vec3& v,
                         double spacing, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  std::uniform_real_distribution<double> jitter(-0.5 * spacing, 0.5 * spacing);
  const Vec3 normal = u.cross(v).normalized();
  const double lu = u.norm(), lv = v.norm();
  for (double s = 0.5 * spacing; s < lu; s += spacing) {
    for (double t = 0.5 * spacing; t < lv; t += spacing) {
      const double ss = std::clamp(s + jitter(rng), 0.0, lu),
                   tt = std::clamp(t + jitter(rng), 0.0, lv);
      const Vec3 p = origin + u / lu * ss + v / lv * tt + normal * n(rng);
      out.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
    }
  }
}

/// A room of w x d x h with two crates and a pillar (well constrained in every direction).
inline Points::Ptr room(double noise, std::uint64_t seed, double spacing = 0.06) {
  std::mt19937_64 rng(seed);
  Points::Ptr c(new Points);
  const double w = 8.0, d = 6.0, h = 3.0;
  sample_plane(*c, {-2, -3, 0}, {w, 0, 0}, {0, d, 0}, spacing, noise, rng);  // floor
  sample_plane(*c, {-2, -3, 0}, {w, 0, 0}, {0, 0, h}, spacing, noise, rng);  // walls
  sample_plane(*c, {-2, 3, 0}, {w, 0, 0}, {0, 0, h}, spacing, noise, rng);
  sample_plane(*c, {-2, -3, 0}, {0, d, 0}, {0, 0, h}, spacing, noise, rng);
  sample_plane(*c, {6, -3, 0}, {0, d, 0}, {0, 0, h}, spacing, noise, rng);
  // A crate at (1.5..2.5, -1.5..-0.5), 1 m high, and a pillar at (3.5..3.9, 1..1.4).
  sample_plane(*c, {1.5, -1.5, 0}, {1, 0, 0}, {0, 0, 1}, spacing, noise, rng);
  sample_plane(*c, {1.5, -1.5, 0}, {0, 1, 0}, {0, 0, 1}, spacing, noise, rng);
  sample_plane(*c, {1.5, -1.5, 1}, {1, 0, 0}, {0, 1, 0}, spacing, noise, rng);
  sample_plane(*c, {3.5, 1.0, 0}, {0.4, 0, 0}, {0, 0, h}, spacing, noise, rng);
  sample_plane(*c, {3.5, 1.0, 0}, {0, 0.4, 0}, {0, 0, h}, spacing, noise, rng);
  return c;
}

/// A corridor along x, 12 m of it: floor and two walls only (nothing fixes x; roll, pitch and
/// yaw are fixed by the floor and walls).
inline Points::Ptr corridor(double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Points::Ptr c(new Points);
  sample_plane(*c, {-6, -1.2, 0}, {12, 0, 0}, {0, 2.4, 0}, 0.06, noise, rng);
  sample_plane(*c, {-6, -1.2, 0}, {12, 0, 0}, {0, 0, 2.5}, 0.06, noise, rng);
  sample_plane(*c, {-6, 1.2, 0}, {12, 0, 0}, {0, 0, 2.5}, 0.06, noise, rng);
  return c;
}

inline Points::Ptr transformed(const Points& in, const Mat3& R, const Vec3& t) {
  Points::Ptr out(new Points);
  for (const auto& p : in.points) {
    const Vec3 q = R * p.getVector3fMap().cast<double>() + t;
    out->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                 static_cast<float>(q.z())));
  }
  return out;
}

}  // namespace legato::aicp::test
