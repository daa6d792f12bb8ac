#include "legato/drivers/codecs/legato_fd_imu.hpp"

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include "codec_checks.hpp"
#include "legato/common/crc32c.hpp"
#include "legato/drivers/codecs/byte_order.hpp"
#include "legato/drivers/codecs/legato_fd_imu_frame.hpp"

namespace legato::drivers {
namespace {

using common::crc32c;
using detail::within;

/// Reads three float32 at `p`; false when any is NaN or infinite.
bool load_vec3(const std::uint8_t* p, Vec3& v) {
  bool finite = true;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const float x = bytes::load_le_f32(p + 4 * i);
    finite = finite && std::isfinite(x);
    v[i] = static_cast<double>(x);
  }
  return finite;
}

/// float32 of `x`; beyond float's range the infinity IEEE rounding gives (a plain conversion of
/// such a value is undefined behaviour in C++).
float to_f32(double x) {
  constexpr auto kMax = static_cast<double>(std::numeric_limits<float>::max());
  if (x > kMax) return std::numeric_limits<float>::infinity();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(x);
}

void store_vec3(std::uint8_t* p, const Vec3& v) {
  for (Eigen::Index i = 0; i < 3; ++i) bytes::store_le_f32(p + 4 * i, to_f32(v[i]));
}

std::uint32_t frame_crc(const std::uint8_t* data) { return crc32c({data, legato_fd::kCrc}); }

}  // namespace

LegatoFdImuDecoder::LegatoFdImuDecoder(const LegatoFdImuConfig& config) : config_(config) {
  if (config.can_id > (config.extended_id ? kCanExtIdMask : kCanStdIdMask)) {
    throw std::invalid_argument("legato_fd: can_id out of range");
  }
  if (!(config.max_angular_rate > 0.0) || !(config.max_specific_force > 0.0)) {
    throw std::invalid_argument("legato_fd: limits must be > 0");
  }
  filters_.add(exact_filter(config.can_id, config.extended_id));
}

Decoded LegatoFdImuDecoder::decode(const CanFrame& frame, ImuReading& out) noexcept {
  if (frame.error || frame.remote) {
    ++counters_.not_data;
    return Decoded::kRefused;
  }
  if (frame.id != config_.can_id || frame.extended != config_.extended_id) {
    ++counters_.unknown_id;
    return Decoded::kRefused;
  }
  if (!frame.fd || frame.len != legato_fd::kFrameLength) {
    ++counters_.wrong_length;
    return Decoded::kRefused;
  }
  const std::uint8_t* d = frame.data.data();
  if (bytes::load_le32(d + legato_fd::kCrc) != frame_crc(d)) {
    ++counters_.bad_crc;
    return Decoded::kRefused;
  }
  if (d[legato_fd::kVersionByte] != legato_fd::kVersion || d[legato_fd::kReserved] != 0 ||
      d[legato_fd::kReserved + 1] != 0 || d[legato_fd::kReserved + 2] != 0) {
    ++counters_.bad_format;
    return Decoded::kRefused;
  }
  Vec3 rate;
  Vec3 force;
  const bool finite_rate = load_vec3(d + legato_fd::kAngularRate, rate);
  const bool finite_force = load_vec3(d + legato_fd::kSpecificForce, force);
  if (!finite_rate || !finite_force) {
    ++counters_.non_finite;
    return Decoded::kRefused;
  }
  if (!within(rate, config_.max_angular_rate) || !within(force, config_.max_specific_force)) {
    ++counters_.out_of_range;
    return Decoded::kRefused;
  }
  const std::uint32_t status = bytes::load_le32(d + legato_fd::kStatus);
  if ((status & config_.refuse_status_mask) != 0) {
    ++counters_.device_fault;
    return Decoded::kRefused;
  }

  const std::uint32_t sequence = bytes::load_le32(d + legato_fd::kSequence);
  const std::uint64_t time_ns = bytes::load_le64(d + legato_fd::kSampleTime);
  std::uint32_t lost = 0;
  if (have_last_) {
    // Modular distance: a counter that wrapped is still ahead; one more than half the range
    // away is behind (a repeat or an old frame).
    const std::uint32_t step = sequence - last_sequence_;
    const bool ahead = step != 0 && step < 0x80000000u && time_ns > last_time_ns_;
    if (!ahead) {
      if (++stale_in_row_ < kLegatoFdResyncAfter) {
        ++counters_.stale;
        return Decoded::kRefused;
      }
      ++counters_.resyncs;  // the device started again: take this frame as the new origin
    } else {
      lost = step - 1;
    }
  }
  stale_in_row_ = 0;
  have_last_ = true;
  last_sequence_ = sequence;
  last_time_ns_ = time_ns;
  if (lost > 0) {
    ++counters_.sequence_gaps;
    counters_.lost_samples += lost;
  }
  ++counters_.frames_accepted;

  out = ImuReading{};
  out.angular_rate = rate;
  out.specific_force = force;
  out.device_time_ns = static_cast<std::int64_t>(time_ns);
  out.has_device_time = true;
  out.sequence = sequence;
  out.has_sequence = true;
  out.lost_samples = lost;
  out.status = status;
  out.has_status = true;
  out.rx_time_ns = frame.rx_time_ns;
  return Decoded::kReading;
}

CanFrame LegatoFdImuEncoder::encode(const LegatoFdImuSample& s, TimeNs rx_time_ns) const {
  CanFrame f;
  f.id = config_.can_id;
  f.extended = config_.extended_id;
  f.fd = true;
  f.bitrate_switch = true;
  f.len = static_cast<std::uint8_t>(legato_fd::kFrameLength);
  f.rx_time_ns = rx_time_ns;
  std::uint8_t* d = f.data.data();
  store_vec3(d + legato_fd::kAngularRate, s.angular_rate);
  store_vec3(d + legato_fd::kSpecificForce, s.specific_force);
  bytes::store_le32(d + legato_fd::kSequence, s.sequence);
  bytes::store_le64(d + legato_fd::kSampleTime, s.sample_time_ns);
  bytes::store_le32(d + legato_fd::kStatus, s.status);
  d[legato_fd::kVersionByte] = legato_fd::kVersion;
  bytes::store_le32(d + legato_fd::kCrc, frame_crc(d));
  return f;
}

}  // namespace legato::drivers
