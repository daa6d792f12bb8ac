// Entry points: read the file, parse the YAML, hand the sections to their readers.
#include "legato/config/load_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "document.hpp"
#include "drivers_section.hpp"
#include "estimator_section.hpp"
#include "link_section.hpp"
#include "robot_section.hpp"
#include "runtime_section.hpp"
#include "yaml_reader.hpp"

namespace legato::config {
namespace {

int line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }

LegatoConfig read_document(const YAML::Node& root, const std::string& file) {
  const detail::Value root_value(file, root, "", root.Mark().is_null() ? 1 : root.Mark().line + 1);
  if (!root.IsMap()) {
    root_value.fail(
        "expected a map with the sections 'robot', 'estimator', 'drivers', 'runtime' and "
        "'link', got " +
        root_value.describe());
  }
  const detail::MapReader top =
      root_value.map({"robot", "estimator", "drivers", "runtime", "link"});

  LegatoConfig cfg;
  cfg.source_file = file;
  detail::read_robot_section(top.get("robot"), cfg);
  cfg.estimator = detail::read_estimator_section(
      top.optional_map("estimator", {"gravity", "nominal_dt_s", "max_dt_s", "history_span_s",
                                     "bias_mode", "imu_noise", "imu_limits", "init", "contact",
                                     "leg_odometry", "gating", "corrections"}),
      cfg.robot);
  if (auto drivers = top.find("drivers")) detail::read_drivers_section(*drivers, cfg);
  cfg.runtime = detail::read_runtime_section(top.optional_map(
      "runtime",
      {"priority", "cpu", "lock_memory", "shm_name", "watchdog_periods", "startup_timeout_s"}));
  cfg.link = detail::read_link_section(top, file);
  return cfg;
}

}  // namespace

namespace detail {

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

LegatoConfig load_config_from_string(const std::string& yaml, const std::string& file_name) {
  const YAML::Node root = detail::parse_one_document(yaml, file_name);
  try {
    return read_document(root, file_name);
  } catch (const YAML::Exception& e) {  // not expected: the readers check before converting
    throw ConfigError(file_name, line_of(e.mark), "", e.msg);
  }
}

LegatoConfig load_config(const std::string& path) {
  return load_config_from_string(detail::read_config_text(path), path);
}

}  // namespace legato::config
