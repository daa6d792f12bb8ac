#pragma once
// Joint velocities from the encoder positions, for robots whose drives report none or report
// them badly (leg_odometry.joint_velocity_source: differentiated): the backward difference of
// two readings, then a first-order low-pass of time constant tau (joint_velocity_filter_s; 0:
// none). Latency: half a reading period from the difference, plus tau from the filter. A reading
// held over several ticks (joints slower than the IMU) keeps its rate; a leg that was stale starts
// over. Fixed-size state, no heap: part of the tick.
#include <array>

#include "legato/estimator/types.hpp"

namespace legato {

class JointRateDifferentiator {
 public:
  explicit JointRateDifferentiator(double filter_time_constant_s) : tau_(filter_time_constant_s) {}

  /// The rate of leg `leg`'s raw positions `q` read at `time_ns` into `rate`. False when there is
  /// no rate yet (the leg's first reading, or the first after reset()).
  bool update(int leg, const LegJointVec& q, TimeNs time_ns, LegJointVec& rate);
  /// Forgets a leg's readings (it was stale or refused).
  void reset(int leg) { legs_[static_cast<std::size_t>(leg)].have_previous = false; }

 private:
  struct LegState {
    bool have_previous = false;
    bool have_rate = false;
    LegJointVec previous = LegJointVec::Zero();
    TimeNs previous_ns = 0;
    LegJointVec rate = LegJointVec::Zero();
  };
  double tau_;
  std::array<LegState, kMaxLegs> legs_{};
};

}  // namespace legato
