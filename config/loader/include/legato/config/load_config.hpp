#pragma once
// legato_config: reads a robot + estimator (+ drivers, runtime, link) YAML file (schema:
// config/hyq.yaml) into the estimator's RobotModel and EstimatorParams and the drivers'
// DriversConfig. Runs once at start-up, never on the real-time path: it allocates, throws and
// touches the file system freely. The robot and estimator alone: robot_config.hpp.
#include <string>

#include "legato/config/robot_config.hpp"
#include "legato/drivers/drivers_config.hpp"
#include "legato/link/link_config.hpp"
#include "legato/runtime/runtime_config.hpp"

namespace legato::config {

/// Everything of a robot's YAML file: the robot and its estimator (RobotConfig, which is all an
/// offline user needs: robot_config.hpp), the CAN drivers, the RT thread and the link.
struct LegatoConfig : RobotConfig {
  /// CAN buses and devices (`drivers:`, docs/can_protocols.md). Without that section: HyQ's
  /// default layout, which only fits a robot shaped like HyQ (has_drivers_section tells).
  drivers::DriversConfig drivers;
  bool has_drivers_section = false;
  /// How the `legato` binary runs its real-time thread (`runtime:`, docs/rt_setup.md).
  runtime::RuntimeConfig runtime;
  /// The perception link (`link:`, docs/wire_protocol.md); disabled unless configured.
  link::LinkConfig link;
};

/// Loads and validates the file at `path`. Throws ConfigError.
LegatoConfig load_config(const std::string& path);

/// Same, from YAML text; `file_name` is used in errors and as source_file. Throws ConfigError.
LegatoConfig load_config_from_string(const std::string& yaml, const std::string& file_name);

}  // namespace legato::config
