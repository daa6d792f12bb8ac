#pragma once
// Fixed-capacity storage of the corrections attached to the history, and the set of recently
// seen (source, sequence) pairs that makes a correction count once. Both sized at construction.
#include <cstdint>
#include <vector>

#include "legato/estimator/correction.hpp"

namespace legato {

struct StoredCorrection {
  Correction c{};
  std::int16_t next = -1;  // next correction attached at the same entry (sorted by capture time)
  bool in_use = false;
  bool evaluated = false;  // counted as applied or gated on its first evaluation
  bool forced = false;     // AICP: applied without the gate (set on its first evaluation)
};

class CorrectionPool {
 public:
  explicit CorrectionPool(int capacity);
  /// A free slot, or -1 when all are in use.
  std::int16_t allocate();
  /// Frees the slot and every slot chained after it.
  void release_chain(std::int16_t first);
  StoredCorrection& at(std::int16_t i) { return slots_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] int in_use() const { return static_cast<int>(slots_.size()) - free_count_; }

 private:
  std::vector<StoredCorrection> slots_;
  std::vector<std::int16_t> free_;
  int free_count_ = 0;
};

class RecentCorrectionIds {
 public:
  explicit RecentCorrectionIds(int capacity) : ids_(static_cast<std::size_t>(capacity), kEmpty) {}
  [[nodiscard]] bool contains(CorrectionSource s, std::uint32_t seq) const;
  void insert(CorrectionSource s, std::uint32_t seq);
  void clear() {
    for (auto& id : ids_) id = kEmpty;
    next_ = 0;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::uint64_t key(CorrectionSource s, std::uint32_t seq) {
    return (static_cast<std::uint64_t>(s) << 32) | seq;
  }
  std::vector<std::uint64_t> ids_;
  std::size_t next_ = 0;
};

}  // namespace legato
