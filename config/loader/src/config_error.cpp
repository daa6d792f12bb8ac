#include <string>
#include <utility>

#include "legato/config/robot_config.hpp"

namespace legato::config {
namespace {

std::string compose_what(const std::string& file, int line, const std::string& key,
                         const std::string& message) {
  // Appended piece by piece (GCC 12 warns falsely on "literal" + std::string at -O3).
  std::string what = file;
  if (line > 0) {
    what += ':';
    what += std::to_string(line);
  }
  what += ": ";
  if (!key.empty()) {
    what += key;
    what += ": ";
  }
  what += message;
  return what;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(compose_what(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace legato::config
