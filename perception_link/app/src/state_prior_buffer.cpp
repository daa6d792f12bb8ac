#include "legato/perception/state_prior_buffer.hpp"

#include <Eigen/Geometry>

namespace legato::perception {
namespace {

Eigen::Quaterniond quat(const std::array<double, 4>& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

void StatePriorBuffer::push(const wire::StateStream& s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++received_;
  if (s.status != 1U) return;  // the estimator is not running yet: no pose to give
  if (running_since_ns_ == 0) running_since_ns_ = s.time_ns;
  if (size_ > 0) {
    const wire::StateStream& last = ring_[(head_ + kCapacity - 1) % kCapacity];
    if (s.time_ns <= last.time_ns) return;
  }
  ring_[head_] = s;
  head_ = (head_ + 1) % kCapacity;
  if (size_ < kCapacity) ++size_;
}

bool StatePriorBuffer::pose_at(std::int64_t t_ns, vo::BasePosePrior& out) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (size_ == 0) return false;
  const std::size_t oldest = (head_ + kCapacity - size_) % kCapacity;
  auto at = [&](std::size_t i) -> const wire::StateStream& {
    return ring_[(oldest + i) % kCapacity];
  };
  if (t_ns < at(0).time_ns || t_ns > at(size_ - 1).time_ns) return false;
  // Binary search for the first state at or after t_ns.
  std::size_t lo = 0, hi = size_ - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid).time_ns < t_ns)
      lo = mid + 1;
    else
      hi = mid;
  }
  const wire::StateStream& b = at(lo);
  const wire::StateStream& a = lo > 0 ? at(lo - 1) : b;
  if (b.time_ns - a.time_ns > kMaxGapNs) return false;
  const double f = b.time_ns == a.time_ns ? 0.0
                                          : static_cast<double>(t_ns - a.time_ns) /
                                                static_cast<double>(b.time_ns - a.time_ns);
  out.p_w_b = (1.0 - f) * vec(a.position) + f * vec(b.position);
  out.q_w_b = quat(a.rotation).slerp(f, quat(b.rotation));
  return true;
}

std::int64_t StatePriorBuffer::latest_ns() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return size_ == 0 ? 0 : ring_[(head_ + kCapacity - 1) % kCapacity].time_ns;
}

std::int64_t StatePriorBuffer::running_since_ns() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return running_since_ns_;
}

std::uint64_t StatePriorBuffer::received() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

}  // namespace legato::perception
