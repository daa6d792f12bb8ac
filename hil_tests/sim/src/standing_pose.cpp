#include "legato/sim/standing_pose.hpp"

#include "legato/estimator/kinematics.hpp"

namespace legato::sim {

double standing_height(const RobotModel& model,
                       const std::array<LegJointVec, kMaxLegs>& nominal_q) {
  LegKinematics k;
  double sum = 0.0;
  for (int l = 0; l < model.num_legs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    leg_forward_kinematics(model.legs[lu], nominal_q[lu], k);
    sum += -k.foot_position.z() + model.legs[lu].foot_radius;
  }
  return model.num_legs > 0 ? sum / model.num_legs : 0.0;
}

}  // namespace legato::sim
