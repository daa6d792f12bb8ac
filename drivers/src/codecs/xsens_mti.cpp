#include "legato/drivers/codecs/xsens_mti.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "codec_checks.hpp"
#include "legato/drivers/codecs/byte_order.hpp"

namespace legato::drivers {
namespace {

using detail::positive;
using detail::require;
using detail::within;

// Payload length of each part, in the order of XsensMtiDecoder::Part (MT CAN message tables).
constexpr std::array<std::uint8_t, 5> kPartLength = {4, 2, 4, 6, 6};
constexpr std::uint8_t kErrorLength = 1;

constexpr std::uint8_t bit(int part) { return static_cast<std::uint8_t>(1u << part); }

Vec3 load_vec3(const std::uint8_t* p, double scale) {
  return {bytes::as_int16(bytes::load_be16(p)) * scale,
          bytes::as_int16(bytes::load_be16(p + 2)) * scale,
          bytes::as_int16(bytes::load_be16(p + 4)) * scale};
}

/// Nearest LSB, saturated to int16; NaN sends 0 (the simulator never asks for one).
std::uint16_t quantize(double value, double scale) {
  double q = std::round(value / scale);
  if (std::isnan(q)) q = 0.0;
  q = std::clamp(q, -32768.0, 32767.0);
  return static_cast<std::uint16_t>(static_cast<std::int16_t>(q));
}

void store_vec3(std::uint8_t* p, const Vec3& v, double scale) {
  for (Eigen::Index i = 0; i < 3; ++i) bytes::store_be16(p + 2 * i, quantize(v[i], scale));
}

}  // namespace

XsensMtiDecoder::XsensMtiDecoder(const XsensMtiConfig& config, double rate_hz)
    : config_(config), period_ns_(rate_hz > 0.0 ? 1e9 / rate_hz : 0.0) {
  require("xsens_mti", positive(rate_hz), "rate_hz must be > 0");
  require("xsens_mti", positive(config.rate_of_turn_scale) && positive(config.acceleration_scale),
          "scales must be > 0");
  require("xsens_mti", config.sample_time_tick_ns > 0, "sample_time_tick_ns must be > 0");
  require("xsens_mti",
          config.sample_time_wrap_ticks >= 2 &&
              config.sample_time_wrap_ticks <= (std::uint64_t{1} << 32),
          "sample_time_wrap_ticks must be in 2..2^32");
  require("xsens_mti", positive(config.max_angular_rate) && positive(config.max_specific_force),
          "limits must be > 0");

  ids_ = {config.sample_time_id, config.group_counter_id, config.status_word_id,
          config.rate_of_turn_id, config.acceleration_id};
  required_ = bit(kRateOfTurn) | bit(kAcceleration);
  if (config.use_sample_time) required_ |= bit(kSampleTime);
  if (config.use_group_counter) required_ |= bit(kGroupCounter);
  if (config.use_status_word) required_ |= bit(kStatusWord);

  const std::uint32_t mask = config.extended_ids ? kCanExtIdMask : kCanStdIdMask;
  require("xsens_mti", config.error_id <= mask, "error id out of range");
  bool have_lead = false;
  for (int p = 0; p < kNumParts; ++p) {
    if ((required_ & bit(p)) == 0) continue;
    const std::uint32_t id = ids_[static_cast<std::size_t>(p)];
    require("xsens_mti", id <= mask, "id out of range");
    require("xsens_mti", id != config.error_id, "a part shares the error id");
    for (int q = 0; q < p; ++q) {
      require("xsens_mti", (required_ & bit(q)) == 0 || ids_[static_cast<std::size_t>(q)] != id,
              "two parts share an id");
    }
    if (!have_lead || id < ids_[lead_]) lead_ = static_cast<Part>(p);
    have_lead = true;
    filters_.add(exact_filter(id, config.extended_ids));
  }
  filters_.add(exact_filter(config.error_id, config.extended_ids));
}

Decoded XsensMtiDecoder::refuse(std::uint64_t& counter, int part) noexcept {
  ++counter;
  // The sample this part belonged to cannot complete; keep it open (so that its other parts are
  // not also counted as orphans) but never emit it, and drop it without a second count.
  if (part == lead_) {
    start();
    open_.poisoned = true;
  } else if (open_.active) {
    open_.poisoned = true;
  }
  return Decoded::kRefused;
}

void XsensMtiDecoder::start() noexcept {
  if (open_.active && !open_.poisoned) ++counters_.incomplete_discarded;
  open_ = Open{};
  open_.active = true;
}

Decoded XsensMtiDecoder::decode(const CanFrame& frame, ImuReading& out) noexcept {
  if (frame.error || frame.remote) {
    ++counters_.not_data;
    return Decoded::kRefused;
  }
  if (frame.extended != config_.extended_ids) {
    ++counters_.unknown_id;
    return Decoded::kRefused;
  }
  if (frame.id == config_.error_id) {
    if (frame.len != kErrorLength) {
      ++counters_.wrong_length;
      return Decoded::kRefused;
    }
    last_error_code_ = frame.data[0];
    ++counters_.device_errors;
    ++counters_.frames_accepted;
    return Decoded::kPart;
  }
  int part = -1;
  for (int p = 0; p < kNumParts; ++p) {
    if ((required_ & bit(p)) != 0 && ids_[static_cast<std::size_t>(p)] == frame.id) part = p;
  }
  if (part < 0) {
    ++counters_.unknown_id;
    return Decoded::kRefused;
  }
  if (frame.len != kPartLength[static_cast<std::size_t>(part)]) {
    return refuse(counters_.wrong_length, part);
  }

  // Parse and check the value before touching the open sample.
  const std::uint8_t* d = frame.data.data();
  std::uint32_t word = 0;
  Vec3 vec = Vec3::Zero();
  switch (part) {
    case kSampleTime:
      word = bytes::load_be32(d);
      if (word >= config_.sample_time_wrap_ticks) return refuse(counters_.out_of_range, part);
      break;
    case kGroupCounter:
      word = bytes::load_be16(d);
      break;
    case kStatusWord:
      word = bytes::load_be32(d);
      break;
    case kRateOfTurn:
      vec = load_vec3(d, config_.rate_of_turn_scale);
      if (!within(vec, config_.max_angular_rate)) return refuse(counters_.out_of_range, part);
      break;
    default:  // kAcceleration
      vec = load_vec3(d, config_.acceleration_scale);
      if (!within(vec, config_.max_specific_force)) return refuse(counters_.out_of_range, part);
      break;
  }

  if (part == lead_) {
    start();
  } else if (!open_.active) {
    ++counters_.orphan_part;
    return Decoded::kRefused;
  } else if ((open_.present & bit(part)) != 0) {
    // A second copy: the open sample lost a part and this one's opener was lost as well.
    if (!open_.poisoned) ++counters_.incomplete_discarded;
    open_ = Open{};
    ++counters_.orphan_part;
    return Decoded::kRefused;
  }
  switch (part) {
    case kSampleTime:
      open_.sample_time = word;
      break;
    case kGroupCounter:
      open_.group_counter = static_cast<std::uint16_t>(word);
      break;
    case kStatusWord:
      open_.status_word = word;
      break;
    case kRateOfTurn:
      open_.rate = vec;
      break;
    default:
      open_.force = vec;
      break;
  }
  open_.present |= bit(part);
  if (open_.poisoned || open_.present != required_) {
    ++counters_.frames_accepted;
    return Decoded::kPart;
  }
  return complete(frame, out);
}

Decoded XsensMtiDecoder::complete(const CanFrame& frame, ImuReading& out) noexcept {
  const Open sample = open_;
  open_ = Open{};
  const bool use_counter = (required_ & bit(kGroupCounter)) != 0;
  const bool use_time = (required_ & bit(kSampleTime)) != 0;

  std::uint64_t lost = 0;
  std::uint64_t ticks = sample.sample_time;
  bool wrapped = false;
  if (have_last_) {
    if (use_counter) {
      const auto delta = static_cast<std::uint16_t>(sample.group_counter - last_counter_);
      if (delta == 0) {
        ++counters_.duplicate_sample;
        return Decoded::kRefused;
      }
      lost = delta - 1u;
    }
    if (use_time) {
      wrapped = sample.sample_time < last_time_raw_;
      const std::uint64_t step = wrapped ? std::uint64_t{sample.sample_time} +
                                               config_.sample_time_wrap_ticks - last_time_raw_
                                         : std::uint64_t{sample.sample_time} - last_time_raw_;
      const double step_ns =
          static_cast<double>(step) * static_cast<double>(config_.sample_time_tick_ns);
      if (!use_counter) {
        if (step == 0) {
          ++counters_.duplicate_sample;
          return Decoded::kRefused;
        }
        // Without a counter the clock tells how many periods passed.
        const double periods = std::round(step_ns / period_ns_);
        lost = periods > 1.0
                   ? static_cast<std::uint64_t>(
                         std::min(periods - 1.0, double{std::numeric_limits<std::uint32_t>::max()}))
                   : 0;
      } else if (lost == 0 && std::abs(step_ns - period_ns_) > 0.5 * period_ns_) {
        ++counters_.period_mismatch;  // e.g. a SampleTime tick other than configured
      }
      ticks = time_ticks_ + step;
    }
  }
  have_last_ = true;
  last_counter_ = sample.group_counter;
  last_time_raw_ = sample.sample_time;
  time_ticks_ = ticks;
  if (wrapped) ++counters_.time_wraps;
  if (lost > 0) {
    ++counters_.counter_jumps;
    counters_.lost_samples += lost;
  }
  ++counters_.frames_accepted;
  ++counters_.samples;

  out = ImuReading{};
  out.angular_rate = sample.rate;
  out.specific_force = sample.force;
  out.has_device_time = use_time;
  out.device_time_ns =
      use_time ? static_cast<std::int64_t>(ticks) * config_.sample_time_tick_ns : 0;
  out.has_sequence = use_counter;
  out.sequence = sample.group_counter;
  out.lost_samples = static_cast<std::uint32_t>(lost);
  out.has_status = (required_ & bit(kStatusWord)) != 0;
  out.status = sample.status_word;
  out.rx_time_ns = frame.rx_time_ns;
  return Decoded::kReading;
}

// ---------------------------------------------------------------------------------------------
// Encoder

XsensMtiEncoder::XsensMtiEncoder(const XsensMtiConfig& config) : config_(config) {
  require("xsens_mti", positive(config.rate_of_turn_scale) && positive(config.acceleration_scale),
          "scales must be > 0");
  require("xsens_mti",
          config.sample_time_wrap_ticks >= 2 &&
              config.sample_time_wrap_ticks <= (std::uint64_t{1} << 32),
          "sample_time_wrap_ticks must be in 2..2^32");
}

XsensMtiFrames XsensMtiEncoder::encode(const XsensMtiSample& s, TimeNs rx_time_ns) const {
  struct Item {
    std::uint32_t id;
    int part;
  };
  std::array<Item, kXsensMaxFrames> items{};
  std::size_t n = 0;
  if (config_.use_sample_time) items[n++] = {config_.sample_time_id, 0};
  if (config_.use_group_counter) items[n++] = {config_.group_counter_id, 1};
  if (config_.use_status_word) items[n++] = {config_.status_word_id, 2};
  items[n++] = {config_.rate_of_turn_id, 3};
  items[n++] = {config_.acceleration_id, 4};
  // The device's transmission order: ascending id.
  std::sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Item& a, const Item& b) { return a.id < b.id; });

  XsensMtiFrames out;
  out.count = n;
  for (std::size_t i = 0; i < n; ++i) {
    CanFrame& f = out.frames[i];
    f.id = items[i].id;
    f.extended = config_.extended_ids;
    f.rx_time_ns = rx_time_ns;
    f.len = kPartLength[static_cast<std::size_t>(items[i].part)];
    std::uint8_t* d = f.data.data();
    switch (items[i].part) {
      case 0:
        bytes::store_be32(
            d, static_cast<std::uint32_t>(s.sample_time_ticks % config_.sample_time_wrap_ticks));
        break;
      case 1:
        bytes::store_be16(d, s.group_counter);
        break;
      case 2:
        bytes::store_be32(d, s.status_word);
        break;
      case 3:
        store_vec3(d, s.angular_rate, config_.rate_of_turn_scale);
        break;
      default:
        store_vec3(d, s.specific_force, config_.acceleration_scale);
        break;
    }
  }
  return out;
}

CanFrame XsensMtiEncoder::encode_error(std::uint8_t code, TimeNs rx_time_ns) const {
  CanFrame f;
  f.id = config_.error_id;
  f.extended = config_.extended_ids;
  f.len = kErrorLength;
  f.data[0] = code;
  f.rx_time_ns = rx_time_ns;
  return f;
}

}  // namespace legato::drivers
