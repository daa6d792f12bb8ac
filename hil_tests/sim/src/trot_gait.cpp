#include "legato/sim/trot_gait.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "legato/sim/world.hpp"

namespace legato::sim {
namespace {
double min_jerk(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }
}  // namespace

GaitSpec trot_gait() { return GaitSpec{}; }

GaitSpec crawl_gait() {
  GaitSpec g;
  g.duty_factor = 0.8;
  g.swing_height = 0.1;
  g.phase_offset = {0.25, 0.75, 0.0, 0.5, 0.0, 0.0};  // LF RF LH RH (config order)
  g.load_ramp_fraction = 0.1;
  return g;
}

TrotGait::TrotGait(const BaseMotion& motion, const GaitSpec& spec,
                   const std::array<Vec3, kMaxLegs>& nominal_feet_base, double foot_radius)
    : motion_(motion),
      spec_(spec),
      nominal_(nominal_feet_base),
      foot_radius_(foot_radius),
      period_(1.0 / motion.spec().gait_frequency_hz),
      gait_start_(motion.spec().stand_duration_s) {}

double TrotGait::stride_start(int leg, long stride) const {
  return gait_start_ +
         (static_cast<double>(stride) + spec_.phase_offset[static_cast<std::size_t>(leg)]) *
             period_;
}

Vec3 TrotGait::foothold(int leg, long stride) const {
  // Touchdown of stride k is at its start; the foot is placed under the hip at mid-stance.
  const double t_td = stride_start(leg, stride);
  const double t_ref = t_td < gait_start_ ? 0.0 : t_td + 0.5 * spec_.duty_factor * period_;
  const BasePose p = motion_.pose(t_ref);
  Vec3 f = p.position + p.rotation * nominal_[static_cast<std::size_t>(leg)];
  const World* world = motion_.spec().world;
  if (world == nullptr) {
    f.z() = foot_radius_;  // flat ground at z = 0
    return f;
  }
  // The sphere's centre stands one radius along the floor normal above the contact point.
  const Vec3 contact(f.x(), f.y(), world->floor_height(f.x(), f.y()));
  return contact + foot_radius_ * world->floor_normal(f.x(), f.y());
}

FootState TrotGait::foot_position_only(int leg, double t) const {
  FootState s;
  const double phase_time =
      (t - gait_start_) / period_ - spec_.phase_offset[static_cast<std::size_t>(leg)];
  const long stride = static_cast<long>(std::floor(phase_time));
  const double phase = phase_time - static_cast<double>(stride);
  // Strides that touched down before the gait started stand on the standing foothold (k = -1).
  const bool standing_stride = stride_start(leg, stride) <= gait_start_ + 1e-9;
  if (t < gait_start_ || phase < spec_.duty_factor) {
    // Standing before the gait starts, or in stance.
    const long k = (t < gait_start_ || standing_stride) ? -1 : stride;
    s.position_world = foothold(leg, k);
    s.stance = true;
    s.stride = k;
    if (k >= 0) {
      s.stance_phase = phase / spec_.duty_factor;
      s.stance_phase_rate = 1.0 / (spec_.duty_factor * period_);
    }
    const double ramp = spec_.load_ramp_fraction * spec_.duty_factor;
    if (k >= 0) {
      const double rise = std::clamp(phase / ramp, 0.0, 1.0);
      const double fall = std::clamp((spec_.duty_factor - phase) / ramp, 0.0, 1.0);
      s.load_weight = std::min(min_jerk(rise), min_jerk(fall));
    } else if (t >= gait_start_) {
      // First stance of a leg whose stride began before the gait: it only unloads.
      const double fall = std::clamp((spec_.duty_factor - phase) / ramp, 0.0, 1.0);
      s.load_weight = phase < spec_.duty_factor ? min_jerk(fall) : 0.0;
    }
    return s;
  }
  // Swing from this stride's foothold to the next one.
  const double sigma = (phase - spec_.duty_factor) / (1.0 - spec_.duty_factor);
  const Vec3 a = foothold(leg, standing_stride ? -1 : stride);
  const Vec3 b = foothold(leg, stride + 1);
  s.position_world = a + (b - a) * min_jerk(sigma);
  s.position_world.z() +=
      spec_.swing_height * std::sin(std::numbers::pi * sigma) * std::sin(std::numbers::pi * sigma);
  s.stance = false;
  s.swing_phase = sigma;
  s.swing_phase_rate = 1.0 / ((1.0 - spec_.duty_factor) * period_);
  s.load_weight = 0.0;
  return s;
}

FootState TrotGait::foot(int leg, double t) const {
  FootState s = foot_position_only(leg, t);
  if (!s.stance) {
    constexpr double h = 1e-5;
    s.velocity_world = (foot_position_only(leg, t + h).position_world -
                        foot_position_only(leg, t - h).position_world) /
                       (2 * h);
  }
  return s;
}

}  // namespace legato::sim
