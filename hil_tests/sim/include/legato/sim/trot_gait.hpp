#pragma once
// Foot placement and swing of a trot (diagonal pairs LF+RH and RF+LH alternate) or a crawl, for
// the base motion: stance feet stay fixed in the world, swing feet move on a smooth arc from their
// lift-off point to the next foothold, placed under the hip at mid-stance.
#include <array>

#include "legato/estimator/robot_model.hpp"
#include "legato/sim/base_motion.hpp"

namespace legato::sim {

struct GaitSpec {
  double duty_factor = 0.6;    // stance share of a stride (trot: 0.5-0.65)
  double swing_height = 0.08;  // m
  /// Phase offset of each leg in the stride, in [0, 1). Trot: LF 0, RF 0.5, LH 0.5, RH 0.
  std::array<double, kMaxLegs> phase_offset{0.0, 0.5, 0.5, 0.0, 0.0, 0.5};
  /// Share of stance over which a foot's load ramps up after touchdown and down before lift-off.
  double load_ramp_fraction = 0.15;
};

struct FootState {
  Vec3 position_world = Vec3::Zero();  // foot centre
  Vec3 velocity_world = Vec3::Zero();
  bool stance = true;
  double load_weight = 1.0;        // share of the body weight this foot carries, before normalising
  long stride = -1;                // index of the stance (-1: the standing foothold)
  double stance_phase = 0.0;       // 0 at touchdown, 1 at lift-off (stance of stride >= 0)
  double stance_phase_rate = 0.0;  // 1/s
  double swing_phase = 0.0;        // 0 at lift-off, 1 at touchdown (swing only)
  double swing_phase_rate = 0.0;   // 1/s
};

/// Trot of Experiment 1 and Logs 3-5: duty 0.6 (paper: 0.5-0.65), diagonal pairs.
GaitSpec trot_gait();
/// Crawl of Logs 1-2: one leg at a time, LH -> LF -> RH -> RF, duty 0.8.
GaitSpec crawl_gait();

class TrotGait {
 public:
  /// `nominal_feet_base` are the feet centres in the base frame in the standing posture.
  TrotGait(const BaseMotion& motion, const GaitSpec& spec,
           const std::array<Vec3, kMaxLegs>& nominal_feet_base, double foot_radius);

  [[nodiscard]] FootState foot(int leg, double t) const;
  [[nodiscard]] const GaitSpec& spec() const { return spec_; }

 private:
  [[nodiscard]] Vec3 foothold(int leg, long stride) const;
  [[nodiscard]] double stride_start(int leg, long stride) const;
  [[nodiscard]] FootState foot_position_only(int leg, double t) const;

  const BaseMotion& motion_;
  GaitSpec spec_;
  std::array<Vec3, kMaxLegs> nominal_;
  double foot_radius_;
  double period_;
  double gait_start_;
};

}  // namespace legato::sim
