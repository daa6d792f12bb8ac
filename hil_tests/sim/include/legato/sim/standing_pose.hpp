#pragma once
#include <array>

#include "legato/estimator/robot_model.hpp"

namespace legato::sim {

/// Height of the base link above flat ground when the legs stand in `nominal_q` with the feet on
/// the ground (mean over the legs of -z of the foot centre, plus the foot radius).
double standing_height(const RobotModel& model, const std::array<LegJointVec, kMaxLegs>& nominal_q);

}  // namespace legato::sim
