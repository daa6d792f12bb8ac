#include "legato/sim/base_motion.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "legato/sim/world.hpp"

namespace legato::sim {
namespace {

constexpr double kKnot = 0.01;  // s

/// Smooth step r(s) = s^3 (10 - 15 s + 6 s^2) on [0, 1] and its integral.
double smoothstep(double s) {
  return s <= 0 ? 0 : s >= 1 ? 1 : s * s * s * (10 - 15 * s + 6 * s * s);
}
double smoothstep_integral(double s) {
  if (s <= 0) return 0.0;
  if (s >= 1) return 0.5 + (s - 1.0);  // integral over [0, 1] is 1/2
  return s * s * s * s * (2.5 - 3.0 * s + s * s);
}

// 4-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGlX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                            0.8611363115940526};
constexpr double kGlW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                            0.3478548451374538};

}  // namespace

BaseMotion::BaseMotion(const BaseMotionSpec& spec) : spec_(spec) {
  std::vector<MotionSegment> plan = spec_.segments;
  if (plan.empty()) {
    plan.push_back({std::numeric_limits<double>::infinity(), spec_.forward_speed,
                    spec_.lateral_speed, spec_.yaw_rate});
  }
  Vec3 previous = Vec3::Zero();
  double t = spec_.stand_duration_s;
  for (const MotionSegment& s : plan) {
    const Vec3 c(s.forward, s.lateral, s.yaw_rate);
    if (c != previous) changes_.push_back({t, c - previous});
    previous = c;
    t += s.duration_s;
  }
  plan_end_s_ = t;
  prefix_command_.assign(1, Vec3::Zero());
  prefix_yaw_offset_.assign(1, 0.0);
  for (const Change& ch : changes_) {
    prefix_command_.push_back(prefix_command_.back() + ch.delta);
    prefix_yaw_offset_.push_back(prefix_yaw_offset_.back() +
                                 ch.delta.z() * (ch.t + 0.5 * spec_.ramp_duration_s));
  }
  knots_.push_back(Vec3(spec_.start_position.x(), spec_.start_position.y(), 0.0));
}

double BaseMotion::activity(double t) const {
  return smoothstep((t - spec_.stand_duration_s) / spec_.ramp_duration_s);
}

std::size_t BaseMotion::first_blending(double t) const {
  // Changes are sorted by time; those that started a full blend time ago are complete.
  const double complete_before = t - spec_.ramp_duration_s;
  std::size_t lo = 0, hi = changes_.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (changes_[mid].t <= complete_before)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

Vec3 BaseMotion::command(double t) const {
  const std::size_t m = first_blending(t);
  Vec3 c = prefix_command_[m];
  for (std::size_t j = m; j < changes_.size() && changes_[j].t < t; ++j)
    c += changes_[j].delta * smoothstep((t - changes_[j].t) / spec_.ramp_duration_s);
  return c;
}

double BaseMotion::heading(double t) const {
  const std::size_t m = first_blending(t);
  double yaw = spec_.start_yaw + prefix_command_[m].z() * t - prefix_yaw_offset_[m];
  for (std::size_t j = m; j < changes_.size() && changes_[j].t < t; ++j) {
    yaw += changes_[j].delta.z() * spec_.ramp_duration_s *
           smoothstep_integral((t - changes_[j].t) / spec_.ramp_duration_s);
  }
  return yaw;
}

Vec3 BaseMotion::horizontal_velocity(double t) const {
  const Vec3 c = command(t);
  const double yaw = heading(t);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  return {cy * c.x() - sy * c.y(), sy * c.x() + cy * c.y(), 0.0};
}

void BaseMotion::extend_knots(double t) const {
  const auto need = static_cast<std::size_t>(std::floor(t / kKnot)) + 1;
  while (knots_.size() < need + 1) {
    const double a = static_cast<double>(knots_.size() - 1) * kKnot;
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < 4; ++i)
      sum += kGlW[i] * horizontal_velocity(a + 0.5 * kKnot * (1 + kGlX[i]));
    knots_.push_back(knots_.back() + 0.5 * kKnot * sum);
  }
}

Vec3 BaseMotion::horizontal_position(double t) const {
  if (t <= 0.0) return knots_.front();
  extend_knots(t);
  const auto k = static_cast<std::size_t>(std::floor(t / kKnot));
  const double a = static_cast<double>(k) * kKnot, h = t - a;
  Vec3 sum = Vec3::Zero();
  if (h > 0.0) {
    for (int i = 0; i < 4; ++i) sum += kGlW[i] * horizontal_velocity(a + 0.5 * h * (1 + kGlX[i]));
  }
  return knots_[k] + 0.5 * h * sum;
}

BasePose BaseMotion::pose(double t) const {
  const double a = activity(t);
  const double yaw = heading(t);
  const double w = 2.0 * std::numbers::pi * spec_.gait_frequency_hz;
  const double phase = w * std::max(0.0, t - spec_.stand_duration_s);

  BasePose p;
  p.position = horizontal_position(t);
  p.position.z() = spec_.start_position.z() + a * spec_.height_amplitude * std::sin(2.0 * phase);
  const Vec3 left(-std::sin(yaw), std::cos(yaw), 0.0);
  p.position += left * (a * spec_.sway_amplitude * std::sin(phase));
  double roll = a * spec_.roll_amplitude * std::sin(phase);
  double pitch = a * spec_.pitch_amplitude * std::sin(2.0 * phase + 0.5);
  if (spec_.world != nullptr) {
    // Keep the height above the ramp and align the trunk with it: the floor rises by
    // slope * cos(yaw) along the heading (nose up: negative pitch) and by -slope * sin(yaw) to
    // the left (left side up: positive roll).
    const double x = p.position.x();
    p.position.z() += spec_.world->base_floor_height(x);
    const double slope = spec_.world->base_floor_slope(x);
    pitch -= std::atan(slope * std::cos(yaw));
    roll += std::atan(-slope * std::sin(yaw));
  }
  p.rotation = rpy_to_matrix(roll, pitch, yaw);
  return p;
}

BaseKinematics BaseMotion::kinematics(double t) const {
  constexpr double h = 1e-4;
  BaseKinematics k;
  k.pose = pose(t);
  const BasePose pm = pose(t - h), pp = pose(t + h);
  k.velocity_world = (pp.position - pm.position) / (2 * h);
  k.acceleration_world = (pp.position - 2.0 * k.pose.position + pm.position) / (h * h);
  // World-frame angular velocity: R(t+h) R(t-h)^T = Exp(w_w 2h).
  auto omega_at = [&](double tc) {
    const Mat3 Ra = pose(tc - h).rotation, Rb = pose(tc + h).rotation;
    return Vec3(quat_log(Quat(Rb * Ra.transpose())) / (2 * h));
  };
  k.angular_velocity_world = omega_at(t);
  k.angular_acceleration_world = (omega_at(t + h) - omega_at(t - h)) / (2 * h);
  return k;
}

}  // namespace legato::sim
