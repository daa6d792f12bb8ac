#include "legato/drivers/codecs/mit_motor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "codec_checks.hpp"
#include "legato/drivers/codecs/byte_order.hpp"

namespace legato::drivers {
namespace {

using detail::positive;
using detail::require;

bool valid_range(double lo, double hi) { return std::isfinite(lo) && std::isfinite(hi) && lo < hi; }

void validate(const MitMotorConfig& c) {
  const std::string who = "motor " + std::to_string(c.motor_id) + ": ";
  require("mit", valid_range(c.position_min, c.position_max), who + "position range is empty");
  require("mit", valid_range(c.velocity_min, c.velocity_max), who + "velocity range is empty");
  require("mit", valid_range(c.effort_min, c.effort_max), who + "effort range is empty");
  require("mit", c.map.direction == 1.0 || c.map.direction == -1.0,
          who + "direction must be +1 or -1");
  require("mit", positive(c.map.gear_ratio), who + "gear_ratio must be > 0");
  require("mit", std::isfinite(c.map.position_offset), who + "position_offset must be finite");
  require("mit", positive(c.kt_nm_per_a) && positive(c.motor_gear_ratio),
          who + "kt_nm_per_a and motor_gear_ratio must be > 0");
  require("mit", c.reply_length == 6 || c.reply_length == 8, who + "reply_length must be 6 or 8");
  require("mit", c.reply_can_id <= kCanStdIdMask, who + "reply_can_id out of range");
}

/// Effort units -> drive output torque (N m).
double torque_factor(const MitMotorConfig& c) {
  return c.effort == MitEffort::kCurrent ? c.kt_nm_per_a * c.motor_gear_ratio : 1.0;
}

double scale(double lo, double hi, std::uint32_t steps) { return (hi - lo) / steps; }

/// Nearest step of [lo, hi], clamped (a non-finite value sends the lower end).
std::uint32_t to_steps(double x, double lo, double hi, std::uint32_t steps) {
  const double q = std::round((x - lo) / scale(lo, hi, steps));
  if (!(q >= 0.0)) return 0;
  return q >= steps ? steps : static_cast<std::uint32_t>(q);
}

}  // namespace

MitDecoder::MitDecoder(std::span<const MitMotorConfig> motors, int bus) {
  for (const MitMotorConfig& m : motors) {
    if (m.map.bus != bus) continue;
    validate(m);
    require("mit", num_drives_ < kMaxDrivesPerBus, "too many drives on one bus");
    for (int i = 0; i < num_drives_; ++i) {
      const MitMotorConfig& other = drives_[static_cast<std::size_t>(i)].config;
      require("mit", other.reply_can_id != m.reply_can_id || other.motor_id != m.motor_id,
              "two drives reply with motor id " + std::to_string(m.motor_id) + " on one id");
    }
    Drive& d = drives_[static_cast<std::size_t>(num_drives_++)];
    d.config = m;
    d.position_scale = scale(m.position_min, m.position_max, mit::kPositionSteps);
    d.velocity_scale = scale(m.velocity_min, m.velocity_max, mit::kFieldSteps12);
    d.effort_scale = scale(m.effort_min, m.effort_max, mit::kFieldSteps12);
    d.torque_factor = torque_factor(m);
    filters_.add(exact_filter(m.reply_can_id, false));
  }
}

Decoded MitDecoder::decode(const CanFrame& frame, JointReading& out) noexcept {
  if (frame.error || frame.remote) {
    ++counters_.not_data;
    return Decoded::kRefused;
  }
  bool known_id = false;
  for (int i = 0; i < num_drives_ && !known_id; ++i) {
    known_id = drives_[static_cast<std::size_t>(i)].config.reply_can_id == frame.id;
  }
  if (frame.extended || !known_id) {
    ++counters_.unknown_id;
    return Decoded::kRefused;
  }
  if (frame.len == 0) {
    ++counters_.wrong_length;
    return Decoded::kRefused;
  }
  Drive* drive = nullptr;
  for (int i = 0; i < num_drives_ && drive == nullptr; ++i) {
    Drive& d = drives_[static_cast<std::size_t>(i)];
    if (d.config.reply_can_id == frame.id && d.config.motor_id == frame.data[0]) drive = &d;
  }
  if (drive == nullptr) {
    ++counters_.unknown_motor;
    return Decoded::kRefused;
  }
  const MitMotorConfig& c = drive->config;
  if (frame.len != c.reply_length) {
    ++counters_.wrong_length;
    return Decoded::kRefused;
  }

  const std::uint8_t* b = frame.data.data();
  const std::uint32_t p_raw = bytes::load_be16(b + 1);
  const std::uint32_t v_raw = (std::uint32_t{b[3]} << 4) | (std::uint32_t{b[4]} >> 4);
  const std::uint32_t e_raw = ((std::uint32_t{b[4]} & 0xFu) << 8) | std::uint32_t{b[5]};
  const double velocity = c.velocity_min + v_raw * drive->velocity_scale;
  const double effort = c.effort_min + e_raw * drive->effort_scale;

  std::int64_t turn = 0;
  if (c.unwrap && drive->have_last) {
    // Choose the turn of the 16-bit window that lands nearest to where the last position and
    // the mean velocity since then predict: with frames 1 ms apart this is the plain "a jump of
    // more than half the window is a wrap" rule, and it stays right across a longer gap as long
    // as the velocity held.
    const bool timed = frame.rx_time_ns > drive->last_rx_ns && drive->last_rx_ns > 0;
    const double dt_s =
        timed ? static_cast<double>(frame.rx_time_ns - drive->last_rx_ns) * 1e-9 : 0.0;
    const double predicted = static_cast<double>(drive->last_counts) +
                             0.5 * (drive->last_velocity + velocity) * dt_s / drive->position_scale;
    constexpr auto kModulus = static_cast<double>(mit::kPositionModulus);
    turn = static_cast<std::int64_t>(std::round((predicted - p_raw) / kModulus));
    if (turn != drive->last_turn) ++counters_.position_wraps;
  }
  const std::int64_t counts = p_raw + turn * mit::kPositionModulus;
  drive->have_last = true;
  drive->last_turn = turn;
  drive->last_counts = counts;
  drive->last_velocity = velocity;
  drive->last_rx_ns = frame.rx_time_ns;

  const double drive_position =
      c.position_min + static_cast<double>(counts) * drive->position_scale;
  const JointMapping& m = c.map;
  out = JointReading{};
  out.leg = static_cast<std::uint8_t>(m.leg);
  out.joint = static_cast<std::uint8_t>(m.joint);
  out.position = m.direction * drive_position / m.gear_ratio + m.position_offset;
  out.velocity = m.direction * velocity / m.gear_ratio;
  out.torque = m.direction * effort * drive->torque_factor * m.gear_ratio;
  out.has_position = true;
  out.has_velocity = true;
  out.has_torque = true;
  if (c.reply_length == 8) {
    out.status = b[7];
    out.has_status = true;
    out.fault = b[7] != 0;
    if (out.fault) ++counters_.drive_faults;
  }
  out.rx_time_ns = frame.rx_time_ns;
  ++counters_.frames_accepted;
  return Decoded::kReading;
}

// ---------------------------------------------------------------------------------------------
// Encoder

MitReplyEncoder::MitReplyEncoder(const MitMotorConfig& config)
    : config_(config), torque_factor_(torque_factor(config)) {
  validate(config);
}

double MitReplyEncoder::position_quantum() const {
  return scale(config_.position_min, config_.position_max, mit::kPositionSteps) /
         config_.map.gear_ratio;
}

double MitReplyEncoder::velocity_quantum() const {
  return scale(config_.velocity_min, config_.velocity_max, mit::kFieldSteps12) /
         config_.map.gear_ratio;
}

double MitReplyEncoder::torque_quantum() const {
  return scale(config_.effort_min, config_.effort_max, mit::kFieldSteps12) * torque_factor_ *
         config_.map.gear_ratio;
}

CanFrame MitReplyEncoder::encode(const JointState& joint, TimeNs rx_time_ns,
                                 std::uint8_t temperature, std::uint8_t error) const {
  const MitMotorConfig& c = config_;
  const JointMapping& m = c.map;
  // Inverse of the mapping (direction is +-1, its own inverse).
  const double drive_position = (joint.position - m.position_offset) * m.gear_ratio * m.direction;
  const double drive_velocity = joint.velocity * m.gear_ratio * m.direction;
  const double effort = joint.torque * m.direction / m.gear_ratio / torque_factor_;

  // Position: nearest step, then modulo 2^16 as the firmware's 16-bit packing does.
  const double step = scale(c.position_min, c.position_max, mit::kPositionSteps);
  double counts = std::round((drive_position - c.position_min) / step);
  if (!std::isfinite(counts)) counts = 0.0;
  const double wrapped = counts - std::floor(counts / static_cast<double>(mit::kPositionModulus)) *
                                      static_cast<double>(mit::kPositionModulus);
  const auto p_raw = static_cast<std::uint32_t>(wrapped);
  const std::uint32_t v_raw =
      to_steps(drive_velocity, c.velocity_min, c.velocity_max, mit::kFieldSteps12);
  const std::uint32_t e_raw = to_steps(effort, c.effort_min, c.effort_max, mit::kFieldSteps12);

  CanFrame f;
  f.id = c.reply_can_id;
  f.len = c.reply_length;
  f.rx_time_ns = rx_time_ns;
  std::uint8_t* b = f.data.data();
  b[0] = c.motor_id;
  bytes::store_be16(b + 1, static_cast<std::uint16_t>(p_raw));
  b[3] = static_cast<std::uint8_t>(v_raw >> 4);
  b[4] = static_cast<std::uint8_t>(((v_raw & 0xFu) << 4) | (e_raw >> 8));
  b[5] = static_cast<std::uint8_t>(e_raw & 0xFFu);
  if (c.reply_length == 8) {
    b[6] = temperature;
    b[7] = error;
  }
  return f;
}

}  // namespace legato::drivers
