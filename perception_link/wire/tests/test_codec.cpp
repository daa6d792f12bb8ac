// Every message survives encode -> parse -> decode bit for bit, and every malformed packet is
// refused with its own reason: truncated, padded, a flipped bit anywhere, a wrong magic, version,
// type, length or auth byte, a reserved byte set, and each out-of-range field.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "legato/common/crc32c.hpp"
#include "legato/wire/codec.hpp"

namespace legato::wire {
namespace {

Covariance6 diagonal_covariance(double translation_var, double rotation_var) {
  Covariance6 c{};
  for (int i = 0; i < 6; ++i) {
    c[static_cast<std::size_t>(covariance_index(i, i))] = i < 3 ? translation_var : rotation_var;
  }
  c[static_cast<std::size_t>(covariance_index(0, 1))] = 0.1 * translation_var;  // correlated
  return c;
}

VoMotion sample_vo() {
  VoMotion m;
  m.t_start_ns = 1'000'000'000;
  m.t_end_ns = 3'500'000'123;
  m.correction_id = 42;
  m.inliers = 187;
  m.reprojection_error_px = 0.61F;
  m.status = kVoKeyFrameChanged;
  m.translation = {0.71, -0.02, 0.003};
  const double a = 0.05;
  m.rotation = {std::cos(a / 2), 0.0, 0.0, std::sin(a / 2)};
  m.covariance = diagonal_covariance(1e-4, 1e-6);
  return m;
}

AicpPose sample_aicp() {
  AicpPose m;
  m.capture_ns = 7'000'000'001;
  m.correction_id = 3;
  m.reference_cloud_id = 2;
  m.overlap = 0.43F;
  m.residual_mean_m = 0.006F;
  m.residual_q50_m = 0.004F;
  m.residual_q_overlap_m = 0.005F;
  m.iterations = 17;
  m.status = kAicpReferenceUpdated | kAicpPartial;
  m.position = {12.5, -3.25, 0.61};
  m.rotation = {0.0, 0.0, 0.0, 1.0};
  m.covariance = diagonal_covariance(4e-4, 3e-5);
  return m;
}

Heartbeat sample_reply() {
  Heartbeat m;
  m.kind = Heartbeat::kReply;
  m.request_sequence = 991;
  m.t1_ns = 100;
  m.t2_ns = 5'000'200;
  m.t3_ns = 5'000'260;
  return m;
}

StateStream sample_state() {
  StateStream m;
  m.time_ns = 123'456'789'000;
  m.tick = 98765;
  m.flags = 0x0203;
  m.stale_legs_mask = 4;
  m.status = 1;
  m.position = {1.0, 2.0, 0.55};
  m.rotation = {1.0, 0.0, 0.0, 0.0};
  m.velocity = {0.4, 0.01, -0.002};
  m.angular_velocity = {0.0, 0.01, 0.2};
  m.position_std = {0.01F, 0.01F, 0.02F};
  m.velocity_std = {0.003F, 0.003F, 0.004F};
  m.attitude_std = {0.001F, 0.001F, 0.01F};
  return m;
}

Health sample_health() {
  Health m;
  m.uptime_ns = 60'000'000'000;
  m.status = kHealthClockValid | kHealthVoRunning;
  m.vo_frames = 600;
  m.vo_failures = 4;
  m.packets_refused = 2;
  m.clock_offset_ns = -123456;
  m.clock_uncertainty_ns = 40000;
  return m;
}

Ack sample_ack() {
  Ack m;
  m.count = 2;
  m.entries[0] = {static_cast<std::uint8_t>(MessageType::kVoMotion), 0, 42};
  m.entries[1] = {static_cast<std::uint8_t>(MessageType::kAicpPose), 1, 3};
  return m;
}

std::vector<Message> all_messages() {
  return {sample_vo(),    sample_aicp(),   sample_reply(),
          sample_state(), sample_health(), sample_ack()};
}

std::vector<std::uint8_t> encode_one(const Message& m, AuthAlgorithm auth = AuthAlgorithm::kNone,
                                     std::uint64_t sequence = 77) {
  Header h;
  h.source_id = 9;
  h.sequence = sequence;
  h.send_ns = 555;
  h.auth = auth;
  std::vector<std::uint8_t> out(kMaxPacketSize);
  out.resize(encode(h, m, out));
  return out;
}

DecodeError decode_all(const std::vector<std::uint8_t>& bytes, Message& out) {
  Frame f;
  const DecodeError e = parse_frame(bytes, f);
  if (e != DecodeError::kNone) return e;
  return decode_payload(f, out);
}

// Re-seals the CRC after a deliberate change, so that the field check (not the CRC) must refuse.
void reseal(std::vector<std::uint8_t>& bytes) {
  const std::size_t crc_at = bytes.size() - kCrcSize;
  const std::uint32_t crc = common::crc32c(std::span(bytes).first(crc_at));
  for (int i = 0; i < 4; ++i)
    bytes[crc_at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

template <typename T>
std::vector<std::uint8_t> with(const T& m) {
  return encode_one(Message{m});
}

TEST(WireCodec, EveryMessageRoundTripsBitForBit) {
  for (const Message& m : all_messages()) {
    const auto bytes = encode_one(m);
    ASSERT_EQ(bytes.size(), packet_size(type_of(m), AuthAlgorithm::kNone)) << type_name(type_of(m));
    Frame f;
    ASSERT_EQ(parse_frame(bytes, f), DecodeError::kNone) << type_name(type_of(m));
    EXPECT_EQ(f.header.type, type_of(m));
    EXPECT_EQ(f.header.source_id, 9);
    EXPECT_EQ(f.header.sequence, 77u);
    EXPECT_EQ(f.header.send_ns, 555);
    EXPECT_TRUE(f.tag.empty());
    Message back;
    ASSERT_EQ(decode_payload(f, back), DecodeError::kNone) << type_name(type_of(m));
    // Bit-for-bit: encoding the decoded message gives the same bytes.
    EXPECT_EQ(encode_one(back), bytes) << type_name(type_of(m));
  }
  Message back;
  ASSERT_EQ(decode_all(encode_one(sample_vo()), back), DecodeError::kNone);
  const auto& vo = std::get<VoMotion>(back);
  EXPECT_EQ(vo.t_end_ns, 3'500'000'123);
  EXPECT_EQ(vo.translation[0], 0.71);
  EXPECT_EQ(vo.covariance[static_cast<std::size_t>(covariance_index(1, 0))], 1e-5);
}

TEST(WireCodec, LayoutIsLittleEndianWithTheDocumentedOffsets) {
  const auto bytes = with(sample_vo());
  EXPECT_EQ(std::memcmp(bytes.data(), "LGTO", 4), 0);
  EXPECT_EQ(bytes[4], kVersion);
  EXPECT_EQ(bytes[5], 1);                        // type VO
  EXPECT_EQ(bytes[6] | (bytes[7] << 8), 9);      // source id
  EXPECT_EQ(bytes[8], 77);                       // sequence, low byte first
  EXPECT_EQ(bytes[24] | (bytes[25] << 8), 256);  // payload length
  EXPECT_EQ(bytes[32 + 16], 42);                 // correction id at payload offset 16
  EXPECT_EQ(bytes.size(), 32u + 256u + 4u);
  EXPECT_EQ(packet_size(MessageType::kAicpPose, AuthAlgorithm::kBlake2b), 32u + 264u + 4u + 32u);
}

TEST(WireCodec, TruncatedOrPaddedPacketsAreRefused) {
  for (const Message& m : all_messages()) {
    const auto bytes = encode_one(m);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      Message out;
      const DecodeError e = decode_all(cut, out);
      EXPECT_NE(e, DecodeError::kNone) << type_name(type_of(m)) << " cut at " << n;
      if (n < kHeaderSize + kCrcSize) {
        EXPECT_EQ(e, DecodeError::kTooShort);
      }
    }
    auto padded = bytes;
    padded.push_back(0);
    Message out;
    EXPECT_EQ(decode_all(padded, out), DecodeError::kBadLength);
  }
}

TEST(WireCodec, EverySingleBitFlipIsRefused) {
  for (const Message& m : all_messages()) {
    const auto bytes = encode_one(m);
    for (std::size_t bit = 0; bit < bytes.size() * 8; ++bit) {
      auto flipped = bytes;
      flipped[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
      Message out;
      EXPECT_NE(decode_all(flipped, out), DecodeError::kNone)
          << type_name(type_of(m)) << " bit " << bit;
    }
  }
}

TEST(WireCodec, HeaderFieldsAreCheckedEachWithItsReason) {
  const auto good = with(sample_vo());
  Message out;
  auto b = good;
  b[0] = 'X';
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadMagic);
  b = good;
  b[4] = 2;
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadVersion);
  b = good;
  b[5] = 0;
  EXPECT_EQ(decode_all(b, out), DecodeError::kUnknownType);
  b = good;
  b[5] = 7;
  EXPECT_EQ(decode_all(b, out), DecodeError::kUnknownType);
  b = good;
  b[5] = 2;  // AICP's length differs from VO's
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadLength);
  b = good;
  b[25] = 0;  // payload length 256 -> 0
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadLength);
  b = good;
  b[26] = 3;  // auth algorithm
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadAuthField);
  b = good;
  b[26] = 2;  // says BLAKE2b but carries no tag: the size disagrees
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadLength);
  b = good;
  b[30] = 1;
  reseal(b);
  EXPECT_EQ(decode_all(b, out), DecodeError::kReservedNotZero);
  b = good;
  b[32 + 29] = 1;  // VO payload reserved byte
  reseal(b);
  EXPECT_EQ(decode_all(b, out), DecodeError::kReservedNotZero);
  b = good;
  b[40] ^= 0x10;  // not resealed
  EXPECT_EQ(decode_all(b, out), DecodeError::kBadCrc);
}

TEST(WireCodec, VoFieldsAreValidated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Message out;
  VoMotion m = sample_vo();
  m.translation[1] = nan;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kNonFinite);
  m = sample_vo();
  m.covariance[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kNonFinite);
  m = sample_vo();
  m.reprojection_error_px = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kNonFinite);
  m = sample_vo();
  m.t_end_ns = m.t_start_ns;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadTimes);
  m = sample_vo();
  m.t_start_ns = 0;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadTimes);
  m = sample_vo();
  m.rotation = {1.0, 0.001, 0.0, 0.0};  // |q| - 1 = 5e-7: accepted
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kNone);
  m.rotation = {1.0, 0.01, 0.0, 0.0};  // 5e-5: refused
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadQuaternion);
  m = sample_vo();
  m.covariance[static_cast<std::size_t>(covariance_index(4, 4))] = 0.0;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadCovariance);
  m = sample_vo();  // symmetric, positive diagonal, but indefinite: c01^2 > c00 c11
  m.covariance[static_cast<std::size_t>(covariance_index(0, 1))] = 2e-4;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadCovariance);
  m = sample_vo();
  m.inliers = 2;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadRange);
  m = sample_vo();
  m.reprojection_error_px = -0.1F;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadRange);
  m = sample_vo();
  m.status = 0x80;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadStatus);
}

TEST(WireCodec, AicpFieldsAreValidated) {
  Message out;
  AicpPose m = sample_aicp();
  m.overlap = 1.01F;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadRange);
  m = sample_aicp();
  m.residual_q50_m = -0.001F;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadRange);
  m = sample_aicp();
  m.position[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kNonFinite);
  m = sample_aicp();
  m.rotation = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadQuaternion);
  m = sample_aicp();
  m.capture_ns = -5;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadTimes);
  m = sample_aicp();
  m.status = 0x04;
  EXPECT_EQ(decode_all(with(m), out), DecodeError::kBadStatus);
}

TEST(WireCodec, HeartbeatStateHealthAndAckFieldsAreValidated) {
  Message out;
  Heartbeat hb;  // a request carries only t1
  hb.t1_ns = 10;
  EXPECT_EQ(decode_all(with(hb), out), DecodeError::kNone);
  hb.t2_ns = 5;
  EXPECT_EQ(decode_all(with(hb), out), DecodeError::kBadTimes);
  Heartbeat reply = sample_reply();
  reply.t3_ns = reply.t2_ns - 1;  // replied before it was received
  EXPECT_EQ(decode_all(with(reply), out), DecodeError::kBadTimes);
  reply = sample_reply();
  reply.kind = 2;
  EXPECT_EQ(decode_all(with(reply), out), DecodeError::kBadRange);

  StateStream s = sample_state();
  s.velocity_std[1] = -1.0F;
  EXPECT_EQ(decode_all(with(s), out), DecodeError::kBadCovariance);
  s = sample_state();
  s.rotation = {0.9, 0.0, 0.0, 0.0};
  EXPECT_EQ(decode_all(with(s), out), DecodeError::kBadQuaternion);
  s = sample_state();
  s.status = 2;
  EXPECT_EQ(decode_all(with(s), out), DecodeError::kBadStatus);
  s = sample_state();
  s.angular_velocity[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode_all(with(s), out), DecodeError::kNonFinite);

  Health h = sample_health();
  h.status = 0x100;
  EXPECT_EQ(decode_all(with(h), out), DecodeError::kBadStatus);
  h = sample_health();
  h.clock_uncertainty_ns = -1;
  EXPECT_EQ(decode_all(with(h), out), DecodeError::kBadRange);

  Ack a = sample_ack();
  a.count = 17;
  EXPECT_EQ(decode_all(with(a), out), DecodeError::kBadRange);
  a = sample_ack();
  a.entries[0].source = 3;  // a heartbeat is not a correction
  EXPECT_EQ(decode_all(with(a), out), DecodeError::kBadRange);
  a = sample_ack();
  a.entries[5].correction_id = 1;  // beyond count
  EXPECT_EQ(decode_all(with(a), out), DecodeError::kReservedNotZero);
}

TEST(WireCodec, EncodeRefusesABufferTooSmall) {
  std::array<std::uint8_t, 100> small{};
  Header h;
  EXPECT_EQ(encode(h, Message{sample_vo()}, small), 0u);
  h.auth = AuthAlgorithm::kHmacSha256;
  std::array<std::uint8_t, 32 + 256 + 4> exact{};  // no room for the tag
  EXPECT_EQ(encode(h, Message{sample_vo()}, exact), 0u);
}

}  // namespace
}  // namespace legato::wire
