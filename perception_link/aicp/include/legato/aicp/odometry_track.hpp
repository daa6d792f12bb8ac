#pragma once
// Where a sweep's lines are placed (paper §V-C, docs/aicp.md): the base poses of legato's state
// stream, with a jump-free copy of their positions. The published position jumps when the
// estimator applies a correction (a VO window, an AICP pose); lines placed across such a jump no
// longer make one rigid cloud, and eq. 7-9 refuse the sweep. The odometry position integrates
// the published velocity instead (world <- base times the base-frame velocity, trapezoid rule):
// continuous through corrections, it follows the same motion between them. A sweep is
// accumulated with odometry_at() and moved into the world by world_offset_at() its end.
// Non-real-time (the perception computer, the simulator's AICP runs); a mutex guards it (the
// link's receive thread pushes, the AICP thread reads).
#include <cstdint>
#include <deque>
#include <mutex>

#include "legato/aicp/point_cloud.hpp"
#include "legato/estimator/types.hpp"

namespace legato::aicp {

class OdometryTrack {
 public:
  /// A published state (time order; an older or equal time is ignored). A gap longer than
  /// kMaxGapNs restarts the odometry position at the published one.
  void push(std::int64_t t_ns, const Quat& q_w_b, const Vec3& p_w_b, const Vec3& v_base);
  /// The orientation and the odometry position at t_ns, interpolated; false when not covered.
  bool odometry_at(std::int64_t t_ns, Mat3& R_w_b, Vec3& p_odometry) const;
  /// The published position less the odometry one at t_ns: what moves a cloud accumulated with
  /// odometry_at() into the world of the published pose then.
  bool world_offset_at(std::int64_t t_ns, Vec3& offset) const;
  [[nodiscard]] std::int64_t latest_ns() const;

  static constexpr std::int64_t kMaxGapNs = 50'000'000;
  static constexpr std::size_t kCapacity = 8192;  // 40 s at 200 Hz, 8 s at 1 kHz

 private:
  struct Entry {
    std::int64_t t_ns;
    Quat q;
    Vec3 p;
    Vec3 v_world;
    Vec3 p_odometry;
  };
  /// The two entries around t (a == b at an exact match); false when not covered.
  bool bracket(std::int64_t t_ns, std::size_t& a, std::size_t& b, double& f) const;

  mutable std::mutex mutex_;
  std::deque<Entry> entries_;
};

/// Moves a reading (its points and its end pose) by `offset`: from the odometry frame into the
/// world (OdometryTrack::world_offset_at its end).
void translate(Reading& reading, const Vec3& offset);

}  // namespace legato::aicp
