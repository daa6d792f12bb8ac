// The robot and estimator sections alone (robot_config.hpp), and the file reading shared with
// load_config(): read the file, parse one YAML document, check the top-level sections.
#include "legato/config/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "document.hpp"
#include "estimator_section.hpp"
#include "robot_section.hpp"
#include "yaml_reader.hpp"

namespace legato::config {
namespace {

int line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }

}  // namespace

namespace detail {

MapReader top_sections(const YAML::Node& root, const std::string& file) {
  const detail::Value root_value(file, root, "", root.Mark().is_null() ? 1 : root.Mark().line + 1);
  if (!root.IsMap()) {
    root_value.fail(
        "expected a map with the sections 'robot', 'estimator', 'drivers', 'runtime' and "
        "'link', got " +
        root_value.describe());
  }
  return root_value.map({"robot", "estimator", "drivers", "runtime", "link"});
}

/// The robot and estimator sections (shared by load_config and load_robot_config).
void read_robot_and_estimator(const MapReader& top, RobotConfig& cfg) {
  read_robot_section(top.get("robot"), cfg);
  if (const std::optional<Value> e = top.find("estimator"); e && e->node().IsMap())
    cfg.nominal_dt_given = static_cast<bool>(e->node()["nominal_dt_s"]);
  cfg.estimator = read_estimator_section(
      top.optional_map("estimator", {"gravity", "nominal_dt_s", "max_dt_s", "history_span_s",
                                     "bias_mode", "imu_noise", "imu_limits", "init", "contact",
                                     "leg_odometry", "gating", "corrections"}),
      cfg.robot);
}

YAML::Node parse_one_document(const std::string& yaml, const std::string& file_name) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& e) {
    std::string message = "YAML syntax error: " + e.msg;
    if (!e.mark.is_null()) message += " (column " + std::to_string(e.mark.column + 1) + ")";
    throw ConfigError(file_name, line_of(e.mark), "", message);
  }
  if (documents.empty()) {
    throw ConfigError(file_name, 0, "", "no YAML document (the file is empty)");
  }
  if (documents.size() > 1) {
    throw ConfigError(file_name, line_of(documents[1].Mark()), "",
                      "expected one YAML document, found " + std::to_string(documents.size()) +
                          " (a line '---' starts another)");
  }
  return documents.front();
}

std::string read_config_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path, 0, "", "is a directory, not a configuration file");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(path, 0, "",
                      "cannot open file: " + (err != 0 ? std::generic_category().message(err)
                                                       : std::string("unknown error")));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, 0, "", "cannot read file");
  return text.str();
}

}  // namespace detail

RobotConfig load_robot_config_from_string(const std::string& yaml, const std::string& file_name) {
  const YAML::Node root = detail::parse_one_document(yaml, file_name);
  try {
    RobotConfig cfg;
    cfg.source_file = file_name;
    detail::read_robot_and_estimator(detail::top_sections(root, file_name), cfg);
    return cfg;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file_name, line_of(e.mark), "", e.msg);
  }
}

RobotConfig load_robot_config(const std::string& path) {
  return load_robot_config_from_string(detail::read_config_text(path), path);
}

}  // namespace legato::config
