#pragma once
// The history ring of the delayed-correction scheme (paper Fig. 6, DESIGN.md "Delayed
// corrections"): per tick the inputs (IMU sample, leg-odometry measurement), the posterior
// (nominal state and covariance) and the head of the list of corrections attached at that tick.
// Allocated once at construction; entries are addressed by a monotonically increasing sequence
// number, the ring position being seq % capacity.
#include <cstdint>
#include <memory>

#include "legato/estimator/state.hpp"

namespace legato {

/// Upper triangle of the 18 x 18 covariance, row by row (P is kept exactly symmetric).
inline constexpr int kCovUpperSize = kStateDim * (kStateDim + 1) / 2;

enum class StepKind : std::uint8_t {
  kIntegrated = 0,  // predicted from the previous entry with the two IMU samples
  kAnchor = 1,      // no integration into this entry (first entry, or after a gap > max_dt)
};

struct HistoryEntry {
  TimeNs time_ns = 0;
  // Inputs.
  Vec3 gyro = Vec3::Zero();  // raw IMU sample of this tick
  Vec3 accel = Vec3::Zero();
  Vec3 lo_velocity = Vec3::Zero();   // leg-odometry base velocity (NaN x when none)
  Vec3 lo_mean_foot = Vec3::Zero();  // weighted mean foot position of that measurement
  std::array<double, 6> lo_cov{};    // its covariance, upper triangle
  Vec3 sole_bias = Vec3::Zero();     // flat soles: the gyro bias they measure (sole_valid)
  std::array<double, 6> sole_cov{};  // its covariance, upper triangle
  // Posterior.
  std::array<double, 19> x{};  // p, v, q (x, y, z, w), b_a, b_w, b_lo
  std::array<double, kCovUpperSize> P{};
  TimeNs last_correction_ns = FilterState::kNoCorrection;
  std::int32_t consecutive_lo_refusals = 0;
  std::int16_t first_correction = -1;  // index into the correction pool, -1 for none
  StepKind kind = StepKind::kAnchor;
  bool lo_valid = false;
  bool sole_valid = false;
};

/// A symmetric 3 x 3 matrix as its upper triangle (xx, xy, xz, yy, yz, zz), and back: how an
/// entry keeps the covariances of its measurements.
inline std::array<double, 6> upper_triangle(const Mat3& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)};
}
inline Mat3 from_upper_triangle(const std::array<double, 6>& u) {
  Mat3 m;
  m << u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5];
  return m;
}

void store_posterior(const FilterState& s, HistoryEntry& e);
/// The filter state of an entry; angular_velocity is recomputed from its gyro sample.
void load_posterior(const HistoryEntry& e, FilterState& s);

class History {
 public:
  explicit History(std::int64_t capacity);

  [[nodiscard]] std::int64_t capacity() const { return capacity_; }
  [[nodiscard]] bool empty() const { return head_ < 0; }
  [[nodiscard]] std::int64_t head() const { return head_; }  // newest sequence number
  [[nodiscard]] std::int64_t oldest() const {
    return head_ < 0 ? 0 : (head_ - capacity_ + 1 > 0 ? head_ - capacity_ + 1 : 0);
  }
  [[nodiscard]] bool contains(std::int64_t seq) const {
    return seq >= oldest() && seq <= head_ && head_ >= 0;
  }
  HistoryEntry& at(std::int64_t seq) { return entries_[static_cast<std::size_t>(seq % capacity_)]; }
  [[nodiscard]] const HistoryEntry& at(std::int64_t seq) const {
    return entries_[static_cast<std::size_t>(seq % capacity_)];
  }
  /// The entry that the next push() will overwrite, or nullptr while the ring is not full.
  HistoryEntry* about_to_be_overwritten();
  /// Appends a new newest entry and returns it (the oldest is overwritten once full).
  HistoryEntry& push();
  void clear() { head_ = -1; }
  /// First entry with time >= t, or -1 when t is after the newest entry. O(log n).
  [[nodiscard]] std::int64_t first_at_or_after(TimeNs t) const;

 private:
  std::int64_t capacity_;
  std::unique_ptr<HistoryEntry[]> entries_;
  std::int64_t head_ = -1;
};

}  // namespace legato
