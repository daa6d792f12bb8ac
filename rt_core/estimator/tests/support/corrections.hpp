#pragma once
// Test support: VO and AICP corrections made from the simulator's ground truth, with noise.
#include <random>
#include <vector>

#include "legato/estimator/correction.hpp"
#include "legato/sim/robot_simulator.hpp"

namespace legato::test {

/// AICP: the base pose at sample `k` of `truth`, with 2 cm / 0.5 deg of noise.
inline Correction aicp_from_truth(const std::vector<sim::SimSample>& s, std::size_t k,
                                  std::uint32_t seq, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double sp = 0.02, st = 0.5 * M_PI / 180.0;
  Correction c;
  c.source = CorrectionSource::kAicp;
  c.sequence = seq;
  c.t_end_ns = s[k].truth.time_ns;
  c.translation = s[k].truth.position + sp * Vec3(n(rng), n(rng), n(rng));
  c.rotation = (s[k].truth.orientation * quat_exp(st * Vec3(n(rng), n(rng), n(rng)))).normalized();
  c.covariance.setZero();
  c.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * sp * sp;
  c.covariance.bottomRightCorner<3, 3>() = Mat3::Identity() * st * st;
  return c;
}

/// VO: the relative translation of the base from sample k0 to k1 in the base frame at k0, 1 cm.
inline Correction vo_from_truth(const std::vector<sim::SimSample>& s, std::size_t k0,
                                std::size_t k1, std::uint32_t seq, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double sp = 0.01;
  Correction c;
  c.source = CorrectionSource::kVisualOdometry;
  c.sequence = seq;
  c.t_start_ns = s[k0].truth.time_ns;
  c.t_end_ns = s[k1].truth.time_ns;
  c.translation =
      s[k0].truth.orientation.conjugate() * (s[k1].truth.position - s[k0].truth.position) +
      sp * Vec3(n(rng), n(rng), n(rng));
  c.rotation = s[k0].truth.orientation.conjugate() * s[k1].truth.orientation;
  c.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  c.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * sp * sp;
  return c;
}

}  // namespace legato::test
