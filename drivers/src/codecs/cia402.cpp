#include "legato/drivers/codecs/cia402.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "codec_checks.hpp"

namespace legato::drivers {
namespace {

using detail::positive;
using detail::require;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::uint32_t width_mask(PdoType t) {
  const int bits = 8 * pdo_type_size(t);
  return bits == 32 ? 0xFFFFFFFFu : (1u << bits) - 1u;
}

/// Raw bits of a field, little-endian.
std::uint32_t load_raw(const std::uint8_t* p, PdoType t) {
  std::uint32_t v = 0;
  for (int i = 0; i < pdo_type_size(t); ++i) v |= std::uint32_t{p[i]} << (8 * i);
  return v;
}

/// The field's value: sign-extended for the signed types.
std::int64_t as_value(std::uint32_t raw, PdoType t) {
  if (!pdo_type_signed(t)) return raw;
  const int bits = 8 * pdo_type_size(t);
  const std::uint32_t sign = 1u << (bits - 1);
  const std::uint32_t mask = width_mask(t);
  const std::int64_t v = raw & mask;
  return (raw & sign) != 0 ? v - (std::int64_t{mask} + 1) : v;
}

/// Wrapped difference of two raw fields of one width, as a signed step.
std::int64_t wrapped_step(std::uint32_t now, std::uint32_t before, PdoType t) {
  const std::uint32_t mask = width_mask(t);
  const std::uint32_t diff = (now - before) & mask;
  const std::uint32_t half = (mask >> 1) + 1u;
  return diff >= half ? std::int64_t{diff} - (std::int64_t{mask} + 1) : std::int64_t{diff};
}

void store_raw(std::uint8_t* p, std::uint32_t v, PdoType t) {
  for (int i = 0; i < pdo_type_size(t); ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::int64_t type_min(PdoType t) {
  return pdo_type_signed(t) ? -(std::int64_t{width_mask(t)} + 1) / 2 : 0;
}
std::int64_t type_max(PdoType t) {
  return pdo_type_signed(t) ? std::int64_t{width_mask(t)} / 2 : std::int64_t{width_mask(t)};
}

/// Nearest integer, saturated to the type (a non-finite value sends 0).
std::uint32_t saturate(double x, PdoType t) {
  double q = std::round(x);
  if (!std::isfinite(q)) q = std::isnan(q) ? 0.0 : q;
  q = std::clamp(q, static_cast<double>(type_min(t)), static_cast<double>(type_max(t)));
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(q)) & width_mask(t);
}

/// Nearest integer modulo the type's width (a counter that wraps).
std::uint32_t wrap(double x, PdoType t) {
  double q = std::round(x);
  if (!std::isfinite(q)) q = 0.0;
  const double modulus = static_cast<double>(std::int64_t{width_mask(t)} + 1);
  q -= std::floor(q / modulus) * modulus;
  return static_cast<std::uint32_t>(q) & width_mask(t);
}

void validate(const Cia402DriveConfig& c) {
  const std::string who = "node " + std::to_string(c.node_id) + ": ";
  require("cia402", c.node_id >= 1 && c.node_id <= 127, who + "node id must be in 1..127");
  require("cia402", c.map.direction == 1.0 || c.map.direction == -1.0,
          who + "direction must be +1 or -1");
  require("cia402", positive(c.map.gear_ratio), who + "gear_ratio must be > 0");
  require("cia402", std::isfinite(c.map.position_offset), who + "position_offset must be finite");
  require("cia402",
          positive(c.counts_per_rev) && positive(c.velocity_units_per_rev_s) &&
              positive(c.rated_torque_nm),
          who + "scales must be > 0");
  require("cia402", c.num_tpdos >= 1 && c.num_tpdos <= kMaxTpdos, who + "1..4 TPDOs");
  std::array<int, 4> mapped{};  // per Cia402Object
  for (int t = 0; t < c.num_tpdos; ++t) {
    const TpdoConfig& pdo = c.tpdos[static_cast<std::size_t>(t)];
    require("cia402", pdo.cob_id <= kCanStdIdMask, who + "COB-ID out of range");
    require("cia402", pdo.length >= 1 && pdo.length <= 8, who + "PDO length must be 1..8");
    require("cia402", pdo.num_entries >= 1 && pdo.num_entries <= kMaxPdoEntries,
            who + "1..8 objects");
    std::uint8_t used = 0;  // bit per byte
    for (int e = 0; e < pdo.num_entries; ++e) {
      const PdoEntry& entry = pdo.entries[static_cast<std::size_t>(e)];
      const int size = pdo_type_size(entry.type);
      require("cia402", entry.offset + size <= pdo.length, who + "an object does not fit its PDO");
      const auto bits = static_cast<std::uint8_t>(((1u << size) - 1u) << entry.offset);
      require("cia402", (used & bits) == 0, who + "objects overlap");
      used |= bits;
      require("cia402", entry.object != Cia402Object::kStatusword || entry.type == PdoType::kUint16,
              who + "statusword must be uint16");
      ++mapped[static_cast<std::size_t>(entry.object)];
    }
  }
  for (int o = 0; o < 4; ++o) {
    require("cia402", mapped[static_cast<std::size_t>(o)] <= 1, who + "an object is mapped twice");
  }
  require("cia402", mapped[0] == 1 && mapped[1] == 1 && mapped[2] == 1,
          who + "position, velocity and torque must each be mapped");
}

}  // namespace

Cia402Decoder::Cia402Decoder(std::span<const Cia402DriveConfig> drives, int bus) {
  for (const Cia402DriveConfig& c : drives) {
    if (c.map.bus != bus) continue;
    validate(c);
    require("cia402", num_drives_ < kMaxDrivesPerBus, "too many drives on one bus");
    const int index = num_drives_++;
    Drive& d = drives_[static_cast<std::size_t>(index)];
    d.map = c.map;
    d.rad_per_count = kTwoPi / c.counts_per_rev;
    d.rad_s_per_unit = kTwoPi / c.velocity_units_per_rev_s;
    d.nm_per_permille = c.rated_torque_nm / 1000.0;
    for (int t = 0; t < c.num_tpdos; ++t) {
      const TpdoConfig& pdo = c.tpdos[static_cast<std::size_t>(t)];
      for (int p = 0; p < num_pdos_; ++p) {
        require("cia402", pdos_[static_cast<std::size_t>(p)].config.cob_id != pdo.cob_id,
                "two TPDOs share COB-ID " + std::to_string(pdo.cob_id));
      }
      pdos_[static_cast<std::size_t>(num_pdos_++)] = {pdo, index};
      filters_.add(exact_filter(pdo.cob_id, false));
    }
  }
}

Decoded Cia402Decoder::decode(const CanFrame& frame, JointReading& out) noexcept {
  if (frame.error || frame.remote) {
    ++counters_.not_data;
    return Decoded::kRefused;
  }
  const Pdo* pdo = nullptr;
  for (int p = 0; p < num_pdos_ && pdo == nullptr && !frame.extended; ++p) {
    if (pdos_[static_cast<std::size_t>(p)].config.cob_id == frame.id) {
      pdo = &pdos_[static_cast<std::size_t>(p)];
    }
  }
  if (pdo == nullptr) {
    ++counters_.unknown_id;
    return Decoded::kRefused;
  }
  if (frame.len != pdo->config.length) {
    ++counters_.wrong_length;
    return Decoded::kRefused;
  }

  Drive& d = drives_[static_cast<std::size_t>(pdo->drive)];
  const JointMapping& m = d.map;
  out = JointReading{};
  out.leg = static_cast<std::uint8_t>(m.leg);
  out.joint = static_cast<std::uint8_t>(m.joint);
  out.rx_time_ns = frame.rx_time_ns;
  for (int e = 0; e < pdo->config.num_entries; ++e) {
    const PdoEntry& entry = pdo->config.entries[static_cast<std::size_t>(e)];
    const std::uint32_t raw = load_raw(frame.data.data() + entry.offset, entry.type);
    switch (entry.object) {
      case Cia402Object::kPositionActual: {
        d.position_counts =
            d.have_position ? d.position_counts + wrapped_step(raw, d.last_position_raw, entry.type)
                            : as_value(raw, entry.type);
        d.have_position = true;
        d.last_position_raw = raw;
        const double motor = static_cast<double>(d.position_counts) * d.rad_per_count;
        out.position = m.direction * motor / m.gear_ratio + m.position_offset;
        out.has_position = true;
        break;
      }
      case Cia402Object::kVelocityActual: {
        const double motor = static_cast<double>(as_value(raw, entry.type)) * d.rad_s_per_unit;
        out.velocity = m.direction * motor / m.gear_ratio;
        out.has_velocity = true;
        break;
      }
      case Cia402Object::kTorqueActual: {
        const double motor = static_cast<double>(as_value(raw, entry.type)) * d.nm_per_permille;
        out.torque = m.direction * motor * m.gear_ratio;
        out.has_torque = true;
        break;
      }
      case Cia402Object::kStatusword:
        out.status = static_cast<std::uint16_t>(raw);
        out.has_status = true;
        out.fault = (out.status & kCia402StatusFault) != 0;
        if (out.fault) ++counters_.drive_faults;
        break;
    }
  }
  ++counters_.frames_accepted;
  return Decoded::kReading;
}

// ---------------------------------------------------------------------------------------------
// Encoder

Cia402TpdoEncoder::Cia402TpdoEncoder(const Cia402DriveConfig& config) : config_(config) {
  validate(config);
}

double Cia402TpdoEncoder::position_quantum() const {
  return kTwoPi / config_.counts_per_rev / config_.map.gear_ratio;
}

double Cia402TpdoEncoder::velocity_quantum() const {
  return kTwoPi / config_.velocity_units_per_rev_s / config_.map.gear_ratio;
}

double Cia402TpdoEncoder::torque_quantum() const {
  return config_.rated_torque_nm / 1000.0 * config_.map.gear_ratio;
}

Cia402Frames Cia402TpdoEncoder::encode(const JointState& joint, TimeNs rx_time_ns,
                                       std::uint16_t statusword) const {
  Cia402Frames out;
  for (int t = 0; t < config_.num_tpdos; ++t) {
    out.frames[out.count++] = encode_tpdo(t, joint, statusword, rx_time_ns);
  }
  return out;
}

CanFrame Cia402TpdoEncoder::encode_tpdo(int index, const JointState& joint,
                                        std::uint16_t statusword, TimeNs rx_time_ns) const {
  if (index < 0 || index >= config_.num_tpdos) {
    throw std::out_of_range("cia402: no TPDO " + std::to_string(index));
  }
  CanFrame f;
  f.rx_time_ns = rx_time_ns;
  const TpdoConfig& pdo = config_.tpdos[static_cast<std::size_t>(index)];
  const JointMapping& m = config_.map;
  f.id = pdo.cob_id;
  f.len = pdo.length;
  for (int e = 0; e < pdo.num_entries; ++e) {
    const PdoEntry& entry = pdo.entries[static_cast<std::size_t>(e)];
    std::uint32_t raw = 0;
    switch (entry.object) {
      case Cia402Object::kPositionActual: {
        const double motor = (joint.position - m.position_offset) * m.gear_ratio * m.direction;
        raw = wrap(motor * config_.counts_per_rev / kTwoPi, entry.type);
        break;
      }
      case Cia402Object::kVelocityActual: {
        const double motor = joint.velocity * m.gear_ratio * m.direction;
        raw = saturate(motor * config_.velocity_units_per_rev_s / kTwoPi, entry.type);
        break;
      }
      case Cia402Object::kTorqueActual: {
        const double motor = joint.torque * m.direction / m.gear_ratio;
        raw = saturate(motor / config_.rated_torque_nm * 1000.0, entry.type);
        break;
      }
      case Cia402Object::kStatusword:
        raw = statusword;
        break;
    }
    store_raw(f.data.data() + entry.offset, raw, entry.type);
  }
  return f;
}

}  // namespace legato::drivers
