// Entry points: read the file, parse the YAML, hand the sections to their readers.
#include "legato/config/load_config.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

#include "document.hpp"
#include "drivers_section.hpp"
#include "link_section.hpp"
#include "runtime_section.hpp"
#include "yaml_reader.hpp"

namespace legato::config {
namespace {

int line_of(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }

LegatoConfig read_document(const YAML::Node& root, const std::string& file) {
  const detail::MapReader top = detail::top_sections(root, file);
  LegatoConfig cfg;
  cfg.source_file = file;
  detail::read_robot_and_estimator(top, cfg);
  if (auto drivers = top.find("drivers")) detail::read_drivers_section(*drivers, cfg);
  // Without estimator.nominal_dt_s, the IMU's period is the one its driver is configured for.
  if (!cfg.nominal_dt_given && cfg.has_drivers_section) {
    cfg.estimator.nominal_dt_s = 1.0 / cfg.drivers.imu.rate_hz;
    if (cfg.estimator.max_dt_s < cfg.estimator.nominal_dt_s)
      throw ConfigError(file, 0, "estimator.max_dt_s",
                        "the IMU's period from drivers.imu.rate_hz (" +
                            std::to_string(cfg.estimator.nominal_dt_s) +
                            " s) is longer than max_dt_s; set estimator.max_dt_s");
  }
  cfg.runtime = detail::read_runtime_section(top.optional_map(
      "runtime",
      {"priority", "cpu", "lock_memory", "shm_name", "watchdog_periods", "startup_timeout_s"}));
  cfg.link = detail::read_link_section(top, file);
  return cfg;
}

}  // namespace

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
