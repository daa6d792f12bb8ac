#pragma once
// The robot and its estimator from a legato YAML file (`robot:` and `estimator:`; schema:
// config/hyq.yaml), without the drivers, the runtime or the perception link: what an offline
// user of the estimator (legato-estimate, a program linked against the installed package)
// needs. The other sections may be present; they are not read here (legato-config-check and
// load_config() check them). Start-up only: allocates, throws and touches the file system.
#include <array>
#include <stdexcept>
#include <string>

#include "legato/estimator/params.hpp"
#include "legato/estimator/robot_model.hpp"
#include "legato/estimator/types.hpp"

namespace legato::config {

struct RobotConfig {
  /// The path (or name) the configuration was loaded from, as given to the loader.
  std::string source_file;
  std::string robot_name;
  RobotModel robot;
  EstimatorParams estimator;
  /// Whether the file gives estimator.nominal_dt_s. When it does not, the IMU's period is taken
  /// from what the robot says it is: the drivers' IMU rate (load_config, the `legato` binary) or
  /// the data (legato-estimate: the median period of the log's first samples).
  bool nominal_dt_given = false;
  /// joint_names[leg][joint]; empty past each leg's num_joints.
  std::array<std::array<std::string, kMaxJointsPerLeg>, kMaxLegs> joint_names;
  /// Standing posture in radians (model angles); zeros where the file gives none.
  std::array<LegJointVec, kMaxLegs> nominal_q = [] {
    std::array<LegJointVec, kMaxLegs> q;
    for (auto& v : q) v.setZero();
    return q;
  }();
};

/// Any problem with a configuration: file missing, YAML syntax, missing or unknown key, wrong type,
/// impossible value. what() is "<file>:<line>: <key>: <message>"; the ":<line>" part is left out
/// when the line is unknown (0, e.g. a missing file) and the "<key>: " part when no key applies.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, std::string message);

  [[nodiscard]] const std::string& file() const { return file_; }
  /// 1-based line in the file; 0 when no line applies.
  [[nodiscard]] int line() const { return line_; }
  /// Dotted path of the offending key, e.g. "robot.legs[2].joints[1].axis"; may be empty.
  [[nodiscard]] const std::string& key() const { return key_; }
  /// The message alone, without file, line and key.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

/// Exit code of tools that stop on a ConfigError.
inline constexpr int kConfigErrorExitCode = 2;

/// Reads and validates the `robot:` and `estimator:` sections of the file at `path`; the same
/// values as load_config() gives for them. Throws ConfigError.
RobotConfig load_robot_config(const std::string& path);

/// Same, from YAML text; `file_name` is used in errors and as source_file. Throws ConfigError.
RobotConfig load_robot_config_from_string(const std::string& yaml, const std::string& file_name);

}  // namespace legato::config
