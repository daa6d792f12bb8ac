#pragma once
// Reading a config file into one YAML document, with ConfigErrors for an unreadable file, a
// syntax error, no document or several. Private to legato_config.
#include <yaml-cpp/yaml.h>

#include <string>

#include "legato/config/robot_config.hpp"
#include "yaml_reader.hpp"

namespace legato::config::detail {

std::string read_config_text(const std::string& path);
YAML::Node parse_one_document(const std::string& yaml, const std::string& file_name);
/// The top-level map with the known sections (robot, estimator, drivers, runtime, link).
MapReader top_sections(const YAML::Node& root, const std::string& file);
/// The robot and estimator sections into cfg (the same for load_config and load_robot_config).
void read_robot_and_estimator(const MapReader& top, RobotConfig& cfg);

}  // namespace legato::config::detail
