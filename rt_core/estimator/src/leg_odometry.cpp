#include "legato/estimator/leg_odometry.hpp"

#include <algorithm>
#include <cmath>

namespace legato {
namespace {

/// Median of up to kMaxLegs + 1 values (insertion sort on a fixed array; no heap).
double median(std::array<double, kMaxLegs + 1> v, int n) {
  const auto nu = static_cast<std::size_t>(n);
  for (std::size_t i = 1; i < nu; ++i) {
    const double key = v[i];
    std::size_t j = i;
    while (j > 0 && v[j - 1] > key) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = key;
  }
  return (nu % 2 == 1) ? v[nu / 2] : 0.5 * (v[nu / 2 - 1] + v[nu / 2]);
}

}  // namespace

LegOdometryMeasurement LegOdometry::measure(const std::array<FootObservation, kMaxLegs>& feet,
                                            int num_legs, const Vec3& angular_rate,
                                            double gyro_variance) {
  LegOdometryMeasurement m;
  const Mat3 W = skew(angular_rate);

  // Per-foot base velocity, eq. 2.
  std::array<Vec3, kMaxLegs> v_foot{};
  std::array<bool, kMaxLegs> voting{};
  int n_voting = 0;
  bool any_impact = false;
  for (int l = 0; l < num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const FootObservation& f = feet[lu];
    if (!f.valid || f.rolling || f.contact.probability < params_.min_contact_probability) continue;
    v_foot[lu] = -f.velocity - W * f.position;
    voting[lu] = true;
    ++n_voting;
  }

  // Slip rejection: component-wise median of the voting feet and the previous measurement.
  if (n_voting > 0) {
    Vec3 consensus;
    for (int axis = 0; axis < 3; ++axis) {
      std::array<double, kMaxLegs + 1> vals{};
      int n = 0;
      for (int l = 0; l < num_legs; ++l) {
        const auto lu = static_cast<std::size_t>(l);
        if (voting[lu]) vals[static_cast<std::size_t>(n++)] = v_foot[lu][axis];
      }
      if (has_last_velocity_) vals[static_cast<std::size_t>(n++)] = last_velocity_[axis];
      consensus[axis] = median(vals, n);
    }
    for (int l = 0; l < num_legs; ++l) {
      const auto lu = static_cast<std::size_t>(l);
      if (voting[lu] && (v_foot[lu] - consensus).norm() > params_.slip_gate) {
        voting[lu] = false;
        m.slipped[lu] = true;
        --n_voting;
      }
    }
  }

  // Probability-weighted combination and its kinematic covariance. The joints' noise is
  // independent between feet; the gyro's is one and the same for all of them, so it enters
  // through the weighted mean foot position: v = -mean(xdot_f) - w x mean(x_f).
  double w_sum = 0.0;
  Vec3 v = Vec3::Zero();
  Vec3 mean_position = Vec3::Zero();
  Mat3 cov = Mat3::Zero();
  for (int l = 0; l < num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    if (!voting[lu]) continue;
    const FootObservation& f = feet[lu];
    const double w = f.contact.probability;
    w_sum += w;
    v += w * v_foot[lu];
    mean_position += w * f.position;
    cov += (w * w) * f.velocity_covariance;
    any_impact = any_impact || f.contact.impact;
    m.used[lu] = true;
  }
  m.stance_legs = n_voting;

  double spread = 0.0;
  if (w_sum > 0.0) {
    v /= w_sum;
    mean_position /= w_sum;
    const Mat3 X = skew(mean_position);
    cov /= (w_sum * w_sum);
    cov += gyro_variance * (X * X.transpose());
    double s2 = 0.0;
    for (int l = 0; l < num_legs; ++l) {
      const auto lu = static_cast<std::size_t>(l);
      if (voting[lu]) s2 += feet[lu].contact.probability * (v_foot[lu] - v).squaredNorm();
    }
    spread = std::sqrt(s2 / (3.0 * w_sum));
  }

  // Adaptive sigma (updated every tick, so that it relaxes after impacts).
  const double s =
      params_.sigma0 + (any_impact ? params_.impact_sigma : 0.0) + params_.spread_gain * spread;
  const double target = params_.beta * params_.sigma0 + (1.0 - params_.beta) * s;
  sigma_ = params_.alpha * sigma_ + (1.0 - params_.alpha) * target;
  m.sigma = sigma_;
  m.spread = spread;

  if (n_voting < std::max(1, params_.min_stance_legs)) {
    m.refusal = LegOdometryRefusal::kTooFewStanceLegs;
    return m;
  }
  if (!(v.norm() <= params_.max_speed)) {
    m.refusal = LegOdometryRefusal::kTooFast;
    return m;
  }
  m.valid = true;
  m.velocity = v;
  m.mean_foot_position = mean_position;
  last_velocity_ = v;
  has_last_velocity_ = true;
  m.covariance = cov + (sigma_ * sigma_) * Mat3::Identity();
  return m;
}

}  // namespace legato
