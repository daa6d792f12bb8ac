#pragma once
// The `robot:` section: kinematic chain of every leg, masses, IMU mounting. Private to
// legato_config.
#include "legato/config/robot_config.hpp"
#include "yaml_reader.hpp"

namespace legato::config::detail {

/// Fills cfg.robot_name, cfg.robot, cfg.joint_names and cfg.nominal_q from `robot`.
void read_robot_section(const Value& robot, RobotConfig& cfg);

}  // namespace legato::config::detail
