#pragma once
// Reading a config file into one YAML document, with ConfigErrors for an unreadable file, a
// syntax error, no document or several. Private to legato_config.
#include <yaml-cpp/yaml.h>

#include <string>

namespace legato::config::detail {

std::string read_config_text(const std::string& path);
YAML::Node parse_one_document(const std::string& yaml, const std::string& file_name);

}  // namespace legato::config::detail
