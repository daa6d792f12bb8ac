#pragma once
// The messages that cross between the control computer (legato) and the perception computer
// (legato-perception). Plain data, fixed size; their byte layouts are in docs/wire_protocol.md
// and in codec.cpp. Times are int64 nanoseconds of the *sender's* CLOCK_MONOTONIC; the receiving
// link maps them into its own clock with the offset it estimates from heartbeats.
#include <array>
#include <cstdint>
#include <variant>

namespace legato::wire {

inline constexpr std::uint32_t kMagic = 0x4F54474CU;  // the bytes "LGTO"
inline constexpr std::uint8_t kVersion = 1;

enum class MessageType : std::uint8_t {
  kVoMotion = 1,
  kAicpPose = 2,
  kHeartbeat = 3,
  kStateStream = 4,
  kHealth = 5,
  kAck = 6,
};

/// Symmetric 6x6 covariance of [translation, rotation vector], upper triangle row by row
/// (c00 c01 .. c05 c11 .. c55): 21 values. Positive definite.
using Covariance6 = std::array<double, 21>;

/// Index of element (r, c) of the symmetric 6x6 matrix in a Covariance6.
constexpr int covariance_index(int r, int c) {
  if (r > c) {
    const int t = r;
    r = c;
    c = t;
  }
  return r * 6 - r * (r - 1) / 2 + (c - r);
}

/// VO relative motion (paper eq. 5-6): the base's motion from t_start to t_end expressed in the
/// base frame at t_start, T_b_b(k-N:k), already moved from camera to base (eq. 3).
struct VoMotion {
  std::int64_t t_start_ns = 0;
  std::int64_t t_end_ns = 0;
  std::uint32_t correction_id = 0;  // per source, counts up; the receiver applies each once
  std::uint32_t inliers = 0;
  float reprojection_error_px = 0.0F;  // mean over the inliers
  std::uint8_t status = 0;             // VoStatus bits
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{1.0, 0.0, 0.0, 0.0};  // unit quaternion w, x, y, z
  Covariance6 covariance{};
};
enum VoStatus : std::uint8_t {
  kVoKeyFrameChanged = 1U << 0,     // this window ends on a new key frame
  kVoImageRotationPrior = 1U << 1,  // no state stream: the rotation prior came from the images
  kVoStatusKnownBits = 0x03U,
};

/// AICP pose (paper §V-C): the base pose in the world at the end of the accumulation window.
struct AicpPose {
  std::int64_t capture_ns = 0;
  std::uint32_t correction_id = 0;
  std::uint32_t reference_cloud_id = 0;
  float overlap = 0.0F;               // Omega in [0, 1]
  float residual_mean_m = 0.0F;       // eq. 7
  float residual_q50_m = 0.0F;        // eq. 8
  float residual_q_overlap_m = 0.0F;  // eq. 9: the Omega-quantile
  std::uint16_t iterations = 0;
  std::uint8_t status = 0;  // AicpStatus bits
  std::array<double, 3> position{};
  std::array<double, 4> rotation{1.0, 0.0, 0.0, 0.0};  // unit quaternion w, x, y, z
  Covariance6 covariance{};
};
enum AicpStatus : std::uint8_t {
  kAicpReferenceUpdated = 1U << 0,  // the reference was replaced for this alignment (forced update)
  // Aligned in part: one or two translation directions that the matched surfaces barely fixed;
  // the covariance is large along them.
  kAicpPartial = 1U << 1,
  kAicpStatusKnownBits = 0x03U,
};

/// Clock-offset probe (NTP's four timestamps): t1 request sent (requester's clock), t2 request
/// received and t3 reply sent (responder's clock); t4, the reply's arrival, is stamped by the
/// requester on receipt and never crosses the wire.
struct Heartbeat {
  enum Kind : std::uint8_t { kRequest = 0, kReply = 1 };
  std::uint8_t kind = kRequest;
  std::uint64_t request_sequence = 0;  // a reply echoes the request's packet sequence
  std::int64_t t1_ns = 0;
  std::int64_t t2_ns = 0;
  std::int64_t t3_ns = 0;
};

/// legato's estimate, streamed to the perception computer (AICP de-skews its scans with it).
struct StateStream {
  std::int64_t time_ns = 0;
  std::uint64_t tick = 0;
  std::uint32_t flags = 0;  // the shared-memory state's flags (legato/state_client.hpp)
  std::uint32_t stale_legs_mask = 0;
  std::uint32_t status = 0;  // 0 initialising, 1 running (the shared-memory state's status)
  std::array<double, 3> position{};
  std::array<double, 4> rotation{1.0, 0.0, 0.0, 0.0};  // world <- base, w x y z
  std::array<double, 3> velocity{};                    // base frame
  std::array<double, 3> angular_velocity{};            // base frame
  std::array<float, 3> position_std{};
  std::array<float, 3> velocity_std{};
  std::array<float, 3> attitude_std{};
};

/// Once a second each way: what the sender's components are doing.
struct Health {
  std::int64_t uptime_ns = 0;
  std::uint32_t status = 0;  // HealthStatus bits
  std::uint32_t vo_frames = 0;
  std::uint32_t vo_failures = 0;
  std::uint32_t aicp_alignments = 0;
  std::uint32_t aicp_failures = 0;
  std::uint32_t packets_refused = 0;
  std::int64_t clock_offset_ns = 0;       // the sender's estimate of (peer clock - own clock)
  std::int64_t clock_uncertainty_ns = 0;  // half the best round trip; 0 when not yet known
};
enum HealthStatus : std::uint32_t {
  kHealthClockValid = 1U << 0,  // the sender can map the peer's times into its own clock
  kHealthStateStreamFlowing = 1U << 1,
  kHealthVoRunning = 1U << 2,
  kHealthAicpRunning = 1U << 3,
  kHealthKnownBits = 0x0FU,
};

/// Receipt of corrections: the perception side resends a correction until it is acknowledged.
struct Ack {
  static constexpr int kMaxEntries = 16;
  struct Entry {
    std::uint8_t source = 0;  // MessageType of the acknowledged correction (1 VO, 2 AICP)
    std::uint8_t result = 0;  // AckResult
    std::uint32_t correction_id = 0;
  };
  std::uint8_t count = 0;
  std::array<Entry, kMaxEntries> entries{};
};
enum class AckResult : std::uint8_t {
  kQueued = 0,     // handed to the RT thread's ring
  kDuplicate = 1,  // received before (this copy was not queued again)
  kRefused = 2,    // valid packet, but the correction cannot be used (e.g. its time is unmapped)
};

using Message = std::variant<VoMotion, AicpPose, Heartbeat, StateStream, Health, Ack>;

[[nodiscard]] MessageType type_of(const Message& m);
[[nodiscard]] const char* type_name(MessageType t);

}  // namespace legato::wire
