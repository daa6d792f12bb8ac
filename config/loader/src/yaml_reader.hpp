#pragma once
// Typed, strict access to a YAML tree that knows where every value came from (file, 1-based line,
// dotted key path), so that each problem becomes a ConfigError pointing at the offending line.
// Private to legato_config.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/types.hpp"

namespace legato::config::detail {

/// Range a number must lie in; the message of a violation names the range.
enum class Bound {
  kAny,          // any finite number
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kUnitInterval  // [0, 1]
};

/// Shortest decimal text that reads back as `x` (for messages).
std::string format_number(double x);

class MapReader;

/// One YAML node with its origin. For a map entry, line() is the line of its key (where a reader
/// looks for "key: value"); for a list entry, the line of the entry itself.
class Value {
 public:
  Value(const std::string& file, YAML::Node node, std::string path, int line);

  [[nodiscard]] const std::string& file() const { return *file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] bool is_null() const { return node_.IsNull(); }

  /// Throws ConfigError(file, line, path, message).
  [[noreturn]] void fail(const std::string& message) const;

  /// A plain scalar that is a finite number within `bound`.
  [[nodiscard]] double number(Bound bound = Bound::kAny) const;
  /// A plain scalar that is a whole number.
  [[nodiscard]] long long integer() const;
  /// Any scalar, as text (null, lists and maps are refused).
  [[nodiscard]] std::string string() const;
  /// The scalar true or false (any other text is refused).
  [[nodiscard]] bool boolean() const;
  /// A list of exactly three finite numbers.
  [[nodiscard]] Vec3 vec3() const;
  /// A list of finite numbers of any length.
  [[nodiscard]] std::vector<double> numbers() const;
  /// The entries of a list, each with its path "<path>[i]".
  [[nodiscard]] std::vector<Value> list() const;
  /// A map whose keys must all be among `allowed_keys` (else: unknown key, with its line).
  [[nodiscard]] MapReader map(std::initializer_list<std::string_view> allowed_keys) const;
  /// As map(), but null (e.g. "estimator:" with nothing below) reads as an empty map.
  [[nodiscard]] MapReader map_or_empty(std::initializer_list<std::string_view> allowed_keys) const;

  /// "null", "a list", "a map" or "'text'": what was found, for messages.
  [[nodiscard]] std::string describe() const;

 private:
  [[nodiscard]] double parse_number() const;

  const std::string* file_;
  YAML::Node node_;
  std::string path_;
  int line_;
};

/// A YAML map whose keys have been checked against the allowed set (unknown and duplicate keys
/// are refused when it is built).
class MapReader {
 public:
  MapReader(const Value& self, std::initializer_list<std::string_view> allowed_keys);

  [[nodiscard]] const std::string& path() const { return self_.path(); }
  /// Line where the map's contents start: the line reported for a missing key.
  [[nodiscard]] int line() const { return line_; }

  [[nodiscard]] bool has(std::string_view key) const;
  /// The value of a required key; throws "missing required key" at line() if absent.
  [[nodiscard]] Value get(std::string_view key) const;
  [[nodiscard]] std::optional<Value> find(std::string_view key) const;
  /// The line of `key` if present, else line().
  [[nodiscard]] int line_of(std::string_view key) const;
  /// Dotted path of a child key.
  [[nodiscard]] std::string child_path(std::string_view key) const;

  /// The map under an optional key; an absent or null key reads as an empty map.
  [[nodiscard]] MapReader optional_map(std::string_view key,
                                       std::initializer_list<std::string_view> allowed_keys) const;

  /// Optional number with a default; the value given (not the default) is bound-checked.
  [[nodiscard]] double number_or(std::string_view key, double fallback, Bound bound) const;
  /// Required number.
  [[nodiscard]] double number(std::string_view key, Bound bound) const;
  /// Optional true / false with a default.
  [[nodiscard]] bool boolean_or(std::string_view key, bool fallback) const;

  /// Throws ConfigError at the line of `key` (or of the map if absent) with path of `key`.
  [[noreturn]] void fail_at(std::string_view key, const std::string& message) const;

 private:
  struct Entry {
    std::string key;
    YAML::Node value;
    int line;
  };
  [[nodiscard]] const Entry* entry(std::string_view key) const;
  void check_known(std::string_view key) const;

  Value self_;
  int line_;
  std::vector<std::string_view> allowed_;  // string literals of the loader
  std::vector<Entry> entries_;
};

/// A whole number in [lo, hi]; `range_text` names the range in the message.
int read_int_in(const Value& v, long long lo, long long hi, const std::string& range_text);

}  // namespace legato::config::detail
