#include "yaml_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace legato::config::detail {
namespace {

/// yaml-cpp marks are 0-based; a null mark (node built without position) maps to `fallback`.
int line_of_mark(const YAML::Mark& mark, int fallback) {
  return mark.is_null() ? fallback : mark.line + 1;
}

/// Tags a plain or explicitly numeric scalar may carry; "!" marks a quoted string.
bool has_numeric_tag(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int" ||
         tag == "!!float" || tag == "!!int";
}

std::string_view strip_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+') text.remove_prefix(1);
  return text;
}

/// True for the YAML and C spellings of NaN and infinity (".nan", "-.Inf", "inf", ...).
bool is_non_finite_spelling(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  if (!text.empty() && text.front() == '.') text.remove_prefix(1);
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower == "nan" || lower == "inf" || lower == "infinity";
}

/// Optimal string alignment distance (Levenshtein with adjacent transpositions), for "did you
/// mean" hints on unknown keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string unknown_key_message(std::string_view key,
                                std::initializer_list<std::string_view> allowed) {
  std::string message = "unknown key '" + std::string(key) + "'";
  std::string_view best;
  std::size_t best_distance = 3;  // hint only for close misspellings
  for (std::string_view candidate : allowed) {
    const std::size_t dist = edit_distance(key, candidate);
    if (dist < best_distance && dist < std::max<std::size_t>(key.size(), 2)) {
      best = candidate;
      best_distance = dist;
    }
  }
  if (!best.empty()) return message + " (did you mean '" + std::string(best) + "'?)";
  message += " (allowed here: ";
  bool first = true;
  for (std::string_view candidate : allowed) {
    if (!first) message += ", ";
    message += candidate;
    first = false;
  }
  return message + ")";
}

}  // namespace

std::string format_number(double x) {
  std::array<char, 64> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return {buf.data(), result.ptr};
}

// ---------------------------------------------------------------------------------------------
// Value

Value::Value(const std::string& file, YAML::Node node, std::string path, int line)
    : file_(&file), node_(node), path_(std::move(path)), line_(line) {}

void Value::fail(const std::string& message) const {
  throw ConfigError(*file_, line_, path_, message);
}

std::string Value::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsSequence()) {
    return "a list of " + std::to_string(node_.size()) +
           (node_.size() == 1 ? " entry" : " entries");
  }
  if (node_.IsMap()) return "a map";
  if (node_.Tag() == "!") return "the quoted string \"" + node_.Scalar() + "\"";
  return "'" + node_.Scalar() + "'";
}

double Value::parse_number() const {
  if (!node_.IsScalar() || !has_numeric_tag(node_)) fail("expected a number, got " + describe());
  const std::string& text = node_.Scalar();
  if (is_non_finite_spelling(text)) fail("must be a finite number, got '" + text + "'");
  const std::string_view digits = strip_plus(text);
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
  if (ec == std::errc::result_out_of_range) fail("number out of range: '" + text + "'");
  if (ec != std::errc() || ptr != digits.data() + digits.size()) {
    fail("expected a number, got '" + text + "'");
  }
  if (!std::isfinite(x)) fail("must be a finite number, got '" + text + "'");
  return x;
}

double Value::number(Bound bound) const {
  const double x = parse_number();
  switch (bound) {
    case Bound::kAny:
      break;
    case Bound::kPositive:
      if (!(x > 0.0)) fail("must be > 0 (got " + format_number(x) + ")");
      break;
    case Bound::kNonNegative:
      if (!(x >= 0.0)) fail("must be >= 0 (got " + format_number(x) + ")");
      break;
    case Bound::kUnitInterval:
      if (!(x >= 0.0 && x <= 1.0)) fail("must be in [0, 1] (got " + format_number(x) + ")");
      break;
  }
  return x;
}

long long Value::integer() const {
  if (!node_.IsScalar() || !has_numeric_tag(node_)) {
    fail("expected a whole number, got " + describe());
  }
  const std::string& text = node_.Scalar();
  const std::string_view digits = strip_plus(text);
  long long n = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec == std::errc::result_out_of_range) fail("number out of range: '" + text + "'");
  if (ec != std::errc() || ptr != digits.data() + digits.size()) {
    fail("expected a whole number, got '" + text + "'");
  }
  return n;
}

std::string Value::string() const {
  if (!node_.IsScalar()) fail("expected a text value, got " + describe());
  return node_.Scalar();
}

bool Value::boolean() const {
  const std::string s = string();
  if (s != "true" && s != "false") fail("must be true or false");
  return s == "true";
}

std::vector<Value> Value::list() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe());
  std::vector<Value> items;
  items.reserve(node_.size());
  std::size_t i = 0;
  for (const YAML::Node& item : node_) {
    items.emplace_back(*file_, item, path_ + "[" + std::to_string(i) + "]",
                       line_of_mark(item.Mark(), line_));
    ++i;
  }
  return items;
}

std::vector<double> Value::numbers() const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + describe());
  std::vector<double> out;
  for (const Value& item : list()) out.push_back(item.number());
  return out;
}

Vec3 Value::vec3() const {
  if (!node_.IsSequence()) fail("expected a list of 3 numbers, got " + describe());
  if (node_.size() != 3) {
    fail("expected a list of 3 numbers, got " + std::to_string(node_.size()) +
         (node_.size() == 1 ? " entry" : " entries"));
  }
  const std::vector<Value> items = list();
  return {items[0].number(), items[1].number(), items[2].number()};
}

MapReader Value::map(std::initializer_list<std::string_view> allowed_keys) const {
  if (!node_.IsMap()) fail("expected a map, got " + describe());
  return {*this, allowed_keys};
}

MapReader Value::map_or_empty(std::initializer_list<std::string_view> allowed_keys) const {
  if (node_.IsNull()) return {*this, allowed_keys};
  return map(allowed_keys);
}

// ---------------------------------------------------------------------------------------------
// MapReader

MapReader::MapReader(const Value& self, std::initializer_list<std::string_view> allowed_keys)
    : self_(self),
      line_(self.node().IsMap() ? line_of_mark(self.node().Mark(), self.line()) : self.line()) {
  allowed_.assign(allowed_keys.begin(), allowed_keys.end());
  if (!self_.node().IsMap()) return;  // null read as empty (map_or_empty)
  // Copies, not references: yaml-cpp's iterators hand out key/value pairs as temporaries.
  for (const auto& pair : self_.node()) {
    const YAML::Node key_node = pair.first;
    const int key_line = line_of_mark(key_node.Mark(), line_);
    if (!key_node.IsScalar()) {
      throw ConfigError(self_.file(), key_line, path(), "map keys must be plain names");
    }
    const std::string& key = key_node.Scalar();
    if (std::find(allowed_keys.begin(), allowed_keys.end(), key) == allowed_keys.end()) {
      throw ConfigError(self_.file(), key_line, child_path(key),
                        unknown_key_message(key, allowed_keys));
    }
    if (const Entry* previous = entry(key)) {
      throw ConfigError(
          self_.file(), key_line, child_path(key),
          "duplicate key (first given at line " + std::to_string(previous->line) + ")");
    }
    entries_.push_back({key, pair.second, key_line});
  }
}

const MapReader::Entry* MapReader::entry(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

void MapReader::check_known(std::string_view key) const {
  // A key the loader asks for but did not allow is a bug in the loader, not in the file.
  if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    throw std::logic_error("legato_config: key '" + std::string(key) + "' read from " + path() +
                           " but not in its allowed set");
  }
}

bool MapReader::has(std::string_view key) const {
  check_known(key);
  return entry(key) != nullptr;
}

std::optional<Value> MapReader::find(std::string_view key) const {
  check_known(key);
  if (const Entry* e = entry(key)) {
    return Value(self_.file(), e->value, child_path(key), e->line);
  }
  return std::nullopt;
}

Value MapReader::get(std::string_view key) const {
  if (std::optional<Value> v = find(key)) return *v;
  throw ConfigError(self_.file(), line_, child_path(key), "missing required key");
}

int MapReader::line_of(std::string_view key) const {
  const Entry* e = entry(key);
  return e != nullptr ? e->line : line_;
}

std::string MapReader::child_path(std::string_view key) const {
  return path().empty() ? std::string(key) : path() + "." + std::string(key);
}

MapReader MapReader::optional_map(std::string_view key,
                                  std::initializer_list<std::string_view> allowed_keys) const {
  if (std::optional<Value> v = find(key)) return v->map_or_empty(allowed_keys);
  const Value absent(self_.file(), YAML::Node(YAML::NodeType::Null), child_path(key), line_);
  return {absent, allowed_keys};
}

double MapReader::number_or(std::string_view key, double fallback, Bound bound) const {
  if (std::optional<Value> v = find(key)) return v->number(bound);
  return fallback;
}

double MapReader::number(std::string_view key, Bound bound) const { return get(key).number(bound); }

bool MapReader::boolean_or(std::string_view key, bool fallback) const {
  if (std::optional<Value> v = find(key)) return v->boolean();
  return fallback;
}

void MapReader::fail_at(std::string_view key, const std::string& message) const {
  throw ConfigError(self_.file(), line_of(key), child_path(key), message);
}

int read_int_in(const Value& v, long long lo, long long hi, const std::string& range_text) {
  const long long n = v.integer();
  if (n < lo || n > hi) v.fail("must be " + range_text + " (got " + std::to_string(n) + ")");
  return static_cast<int>(n);
}

}  // namespace legato::config::detail
