#include "drivers_readers.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace legato::config::detail {
namespace {

/// A plain (unquoted) scalar; quoted text is a string, never a number or a boolean.
bool is_plain_scalar(const Value& v) { return v.node().IsScalar() && v.node().Tag() != "!"; }

std::string list_names(std::initializer_list<std::string_view> names) {
  std::string text;
  for (std::string_view n : names) {
    if (!text.empty()) text += ", ";
    text += "'";
    text += n;
    text += "'";
  }
  return text;
}

}  // namespace

bool read_bool(const Value& v) {
  if (is_plain_scalar(v)) {
    const std::string& s = v.node().Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  v.fail("expected true or false, got " + v.describe());
}

std::uint64_t read_unsigned(const Value& v, std::uint64_t max) {
  const std::string range = "in 0.." + std::to_string(max) + " (" + hex_id(max) + ")";
  if (is_plain_scalar(v)) {
    const std::string& s = v.node().Scalar();
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
      std::uint64_t n = 0;
      const auto [ptr, ec] = std::from_chars(s.data() + 2, s.data() + s.size(), n, 16);
      if (ec == std::errc() && ptr == s.data() + s.size()) {
        if (n > max) v.fail("must be " + range + ", got " + s);
        return n;
      }
      v.fail("expected a whole number (decimal or 0x hex), got '" + s + "'");
    }
  }
  const long long n = v.integer();
  if (n < 0 || static_cast<std::uint64_t>(n) > max) {
    v.fail("must be " + range + ", got " + std::to_string(n));
  }
  return static_cast<std::uint64_t>(n);
}

std::pair<double, double> read_range(const Value& v) {
  if (!v.node().IsSequence() || v.node().size() != 2) {
    v.fail("expected [min, max], got " + v.describe());
  }
  const std::vector<Value> items = v.list();
  const double lo = items[0].number();
  const double hi = items[1].number();
  if (!(lo < hi)) {
    v.fail("min (" + format_number(lo) + ") must be below max (" + format_number(hi) + ")");
  }
  return {lo, hi};
}

double read_direction(const Value& v) {
  const double d = v.number();
  if (d != 1.0 && d != -1.0) v.fail("must be +1 or -1 (got " + format_number(d) + ")");
  return d;
}

std::size_t read_choice(const Value& v, std::initializer_list<std::string_view> names) {
  const std::string s = v.string();
  std::size_t i = 0;
  for (std::string_view n : names) {
    if (s == n) return i;
    ++i;
  }
  v.fail("must be one of " + list_names(names) + " (got '" + s + "')");
}

std::string hex_id(std::uint64_t id) {
  std::array<char, 24> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), id, 16);
  std::string digits(buf.data(), result.ptr);
  for (char& c : digits) {
    if (c >= 'a' && c <= 'f') c = static_cast<char>(c - 'a' + 'A');
  }
  while (digits.size() < 3) digits.insert(digits.begin(), '0');
  return "0x" + digits;
}

int read_bus(const Value& v, const drivers::DriversConfig& cfg) {
  const std::string name = v.string();
  const int bus = cfg.find_bus(name);
  if (bus < 0) {
    std::string names;
    for (const drivers::BusConfig& b : cfg.buses) {
      if (!names.empty()) names += ", ";
      names += b.name;
    }
    v.fail("no bus '" + name + "' in drivers.buses (buses: " + names + ")");
  }
  return bus;
}

std::optional<std::string> IdClaims::claim(int bus, std::uint32_t id, bool extended,
                                           std::string_view kind, bool shareable, std::string owner,
                                           int line) {
  for (const Claim& c : claims_) {
    if (c.bus != bus || c.id != id || c.extended != extended) continue;
    if (shareable && c.shareable && c.kind == kind) continue;
    std::string message = "CAN id " + hex_id(id);
    message += " is already used on bus '";
    message += cfg_.buses[static_cast<std::size_t>(bus)].name;
    message += "' by " + c.owner + " (line " + std::to_string(c.line) + ")";
    return message;
  }
  claims_.push_back({bus, id, extended, std::string(kind), shareable, std::move(owner), line});
  return std::nullopt;
}

}  // namespace legato::config::detail
