#include "legato/estimator/joint_rate.hpp"

namespace legato {

bool JointRateDifferentiator::update(int leg, const LegJointVec& q, TimeNs time_ns,
                                     LegJointVec& rate) {
  LegState& s = legs_[static_cast<std::size_t>(leg)];
  if (!s.have_previous) {
    s.have_previous = true;
    s.have_rate = false;
    s.previous = q;
    s.previous_ns = time_ns;
    return false;
  }
  if (time_ns > s.previous_ns) {  // a new reading; a held one keeps the rate it had
    const double dt = static_cast<double>(time_ns - s.previous_ns) * kNsToS;
    const LegJointVec raw = (q - s.previous) / dt;
    if (tau_ > 0.0 && s.have_rate) {
      s.rate += (dt / (tau_ + dt)) * (raw - s.rate);
    } else {
      s.rate = raw;
    }
    s.have_rate = true;
    s.previous = q;
    s.previous_ns = time_ns;
  }
  rate = s.rate;
  return s.have_rate;
}

}  // namespace legato
