#pragma once
// The `estimator:` section: every tunable of EstimatorParams, each optional with the default of
// params.hpp. Private to legato_config.
#include "legato/estimator/params.hpp"
#include "legato/estimator/robot_model.hpp"
#include "yaml_reader.hpp"

namespace legato::config::detail {

/// Reads `estimator` (a map, or null for all defaults); `robot` bounds robot-dependent values
/// such as leg_odometry.min_stance_legs.
EstimatorParams read_estimator_section(const MapReader& estimator, const RobotModel& robot);

}  // namespace legato::config::detail
