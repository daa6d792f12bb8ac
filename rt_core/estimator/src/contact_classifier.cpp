#include "legato/estimator/contact_classifier.hpp"

#include <Eigen/LU>
#include <cmath>

namespace legato {

FootContact ContactClassifier::update(int leg, double force_z, double dt) {
  LegState& s = legs_[static_cast<std::size_t>(leg)];
  FootContact out;
  out.force_z = force_z;

  // Impact: the force rises faster than impact_force_rate (touchdown, a kick from the ground).
  if (s.has_previous && dt > 0.0) {
    const double rate = (force_z - s.previous_force_z) / dt;
    if (std::abs(rate) > params_.impact_force_rate) s.impact_time_left = params_.impact_hold_s;
  }
  s.impact_time_left = std::max(0.0, s.impact_time_left - dt);
  out.impact = s.impact_time_left > 0.0;
  s.previous_force_z = force_z;
  s.has_previous = true;

  switch (params_.model) {
    case ContactModel::kLogistic:
      out.probability = 1.0 / (1.0 + std::exp(-(params_.beta0 + params_.beta1 * force_z)));
      break;
    case ContactModel::kSchmittTrigger:
      if (force_z > params_.schmitt_high_n) s.schmitt_in_contact = true;
      if (force_z < params_.schmitt_low_n) s.schmitt_in_contact = false;
      out.probability = s.schmitt_in_contact ? 1.0 : 0.0;
      break;
  }
  return out;
}

void ContactClassifier::reset(int leg) { legs_[static_cast<std::size_t>(leg)] = LegState{}; }

Vec3 ground_reaction_force(const LegJacobian& J, const LegJointVec& tau,
                           const LegJointVec& tau_gravity, int num_joints) {
  constexpr double kDamping = 1e-9;
  const LegJointVec tau_ext = (tau - tau_gravity).head(kMaxJointsPerLeg);
  Vec3 rhs = Vec3::Zero();
  Mat3 JJt = kDamping * Mat3::Identity();
  for (int j = 0; j < num_joints; ++j) {
    rhs -= J.col(j) * tau_ext[j];
    JJt += J.col(j) * J.col(j).transpose();
  }
  return JJt.inverse() * rhs;  // 3x3 closed form; J J^T + lambda I is positive definite
}

}  // namespace legato
