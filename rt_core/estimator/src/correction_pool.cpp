#include "legato/estimator/correction_pool.hpp"

namespace legato {

CorrectionPool::CorrectionPool(int capacity)
    : slots_(static_cast<std::size_t>(capacity)), free_(static_cast<std::size_t>(capacity)) {
  // Free list as a stack: free_[0 .. free_count_) with the lowest index on top.
  for (int i = 0; i < capacity; ++i) {
    free_[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(capacity - 1 - i);
  }
  free_count_ = capacity;
}

std::int16_t CorrectionPool::allocate() {
  if (free_count_ == 0) return -1;
  const std::int16_t i = free_[static_cast<std::size_t>(--free_count_)];
  StoredCorrection& s = at(i);
  s = StoredCorrection{};
  s.in_use = true;
  return i;
}

void CorrectionPool::release_chain(std::int16_t first) {
  for (std::int16_t i = first; i >= 0;) {
    StoredCorrection& s = at(i);
    const std::int16_t next = s.next;
    s.in_use = false;
    s.next = -1;
    free_[static_cast<std::size_t>(free_count_++)] = i;
    i = next;
  }
}

bool RecentCorrectionIds::contains(CorrectionSource s, std::uint32_t seq) const {
  const std::uint64_t k = key(s, seq);
  for (const std::uint64_t id : ids_)
    if (id == k) return true;
  return false;
}

void RecentCorrectionIds::insert(CorrectionSource s, std::uint32_t seq) {
  ids_[next_] = key(s, seq);
  next_ = (next_ + 1) % ids_.size();
}

}  // namespace legato
