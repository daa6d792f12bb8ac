#include "legato/estimator/history.hpp"

namespace legato {

void store_posterior(const FilterState& s, HistoryEntry& e) {
  e.time_ns = s.time_ns;
  const NominalState& x = s.x;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    e.x[i] = x.position[ii];
    e.x[3 + i] = x.velocity[ii];
    e.x[10 + i] = x.accel_bias[ii];
    e.x[13 + i] = x.gyro_bias[ii];
    e.x[16 + i] = x.lo_bias[ii];
  }
  e.x[6] = x.orientation.x();
  e.x[7] = x.orientation.y();
  e.x[8] = x.orientation.z();
  e.x[9] = x.orientation.w();
  e.last_correction_ns = s.last_correction_ns;
  std::size_t k = 0;
  for (int r = 0; r < kStateDim; ++r)
    for (int c = r; c < kStateDim; ++c) e.P[k++] = s.P(r, c);
}

void load_posterior(const HistoryEntry& e, FilterState& s) {
  s.time_ns = e.time_ns;
  NominalState& x = s.x;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    x.position[ii] = e.x[i];
    x.velocity[ii] = e.x[3 + i];
    x.accel_bias[ii] = e.x[10 + i];
    x.gyro_bias[ii] = e.x[13 + i];
    x.lo_bias[ii] = e.x[16 + i];
  }
  x.orientation = Quat(e.x[9], e.x[6], e.x[7], e.x[8]);
  s.last_correction_ns = e.last_correction_ns;
  std::size_t k = 0;
  for (int r = 0; r < kStateDim; ++r)
    for (int c = r; c < kStateDim; ++c) {
      s.P(r, c) = e.P[k];
      s.P(c, r) = e.P[k];
      ++k;
    }
  s.angular_velocity = e.gyro - x.gyro_bias;
}

History::History(std::int64_t capacity)
    : capacity_(capacity < 2 ? 2 : capacity),
      entries_(std::make_unique<HistoryEntry[]>(static_cast<std::size_t>(capacity_))) {}

HistoryEntry* History::about_to_be_overwritten() {
  if (head_ + 1 < capacity_) return nullptr;
  return &at(head_ + 1);
}

HistoryEntry& History::push() {
  ++head_;
  HistoryEntry& e = at(head_);
  e = HistoryEntry{};
  return e;
}

std::int64_t History::first_at_or_after(TimeNs t) const {
  if (head_ < 0 || at(head_).time_ns < t) return -1;
  std::int64_t lo = oldest(), hi = head_;
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    if (at(mid).time_ns < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace legato
