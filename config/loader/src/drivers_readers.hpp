#pragma once
// Small typed readers the `drivers:` section needs beyond yaml_reader's: booleans, CAN ids in
// decimal or 0x hex, [min, max] ranges, named choices, bus names, and the per-bus register of
// CAN ids that catches two devices sending with one id. Private to legato_config.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "legato/drivers/drivers_config.hpp"
#include "yaml_reader.hpp"

namespace legato::config::detail {

/// true or false (YAML 1.2 core spellings: true, True, TRUE, false, False, FALSE).
bool read_bool(const Value& v);

/// A whole number in [0, max], written in decimal or as 0x hex (CAN ids, masks).
std::uint64_t read_unsigned(const Value& v, std::uint64_t max);

/// [min, max] with min < max, finite.
std::pair<double, double> read_range(const Value& v);

/// +1 or -1.
double read_direction(const Value& v);

/// One of `names` (e.g. {"mit", "canopen402"}); returns its index.
std::size_t read_choice(const Value& v, std::initializer_list<std::string_view> names);

/// "0x1A0".
std::string hex_id(std::uint64_t id);

/// The index of the bus a device names (a bus of drivers.buses).
int read_bus(const Value& v, const drivers::DriversConfig& cfg);

/// Every CAN id claimed on each bus. Ids are unique per bus and frame format, except that one
/// `shared_kind` (the MIT master id all drives of a bus reply on) may be claimed repeatedly by
/// owners of that same kind.
class IdClaims {
 public:
  /// `cfg` names the buses in messages; it must outlive the register.
  explicit IdClaims(const drivers::DriversConfig& cfg) : cfg_(cfg) {}

  /// Registers `id`; returns the message of a conflict with an earlier claim, if any.
  std::optional<std::string> claim(int bus, std::uint32_t id, bool extended, std::string_view kind,
                                   bool shareable, std::string owner, int line);

 private:
  struct Claim {
    int bus;
    std::uint32_t id;
    bool extended;
    std::string kind;
    bool shareable;
    std::string owner;
    int line;
  };
  const drivers::DriversConfig& cfg_;
  std::vector<Claim> claims_;
};

}  // namespace legato::config::detail
