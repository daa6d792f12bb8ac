#pragma once
// Test support: HyQ from config/hyq.yaml, the simulated robot, and a loop that runs the estimator
// over a scenario and measures its errors against the ground truth.
#include <cmath>
#include <functional>
#include <string>

#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato::test {

inline const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

/// A simulator spec for HyQ standing `stand_s`, then ramping to `speed` m/s forward.
inline sim::SimulatorSpec hyq_walk(double stand_s, double speed, double yaw_rate = 0.0) {
  sim::SimulatorSpec s;
  s.motion.start_position = Vec3(0, 0, sim::standing_height(hyq().robot, hyq().nominal_q));
  s.motion.stand_duration_s = stand_s;
  s.motion.ramp_duration_s = 2.0;
  s.motion.forward_speed = speed;
  s.motion.yaw_rate = yaw_rate;
  s.imu = sim::ideal_profile();
  s.errors = sim::LegErrors::none();  // ideal legs: the tests add what they study
  s.vibration = sim::ImpactVibration::none();
  return s;
}

struct RunErrors {
  double velocity_rms = 0.0;  // m/s, base velocity (base frame) after initialisation
  double velocity_max = 0.0;
  Vec3 position_drift = Vec3::Zero();  // (p_est - p_est0) - (p_true - p_true0) at the end
  double distance = 0.0;               // travelled by the true base after initialisation
  double yaw_error_end = 0.0;          // rad
  double tilt_error_max = 0.0;         // rad, roll/pitch error
  long ticks_running = 0;
};

inline double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

/// Runs the estimator (initialising itself while the robot stands) for `duration_s`;
/// `skip_s` of running time is left out of the velocity statistics. `on_tick` sees each step.
inline RunErrors run_scenario(
    Estimator& est, sim::RobotSimulator& simulator, double duration_s, double skip_s = 0.0,
    const std::function<void(const sim::SimSample&, const Estimator&)>& on_tick = {}) {
  RunErrors e;
  const long n = std::lround(duration_s * simulator.spec().rate_hz);
  bool started = false;
  Vec3 p_est0 = Vec3::Zero(), p_true0 = Vec3::Zero(), p_prev = Vec3::Zero();
  double sum_v2 = 0.0;
  long n_v = 0;
  TimeNs t_running0 = 0;
  for (long k = 0; k < n; ++k) {
    const sim::SimSample& s = simulator.step();
    est.tick(s.imu, s.joints);
    if (on_tick) on_tick(s, est);
    if (est.status() != EstimatorStatus::kRunning) continue;
    const BaseStateEstimate b = est.posterior_estimate();
    if (!started) {
      started = true;
      p_est0 = b.position;
      p_true0 = s.truth.position;
      p_prev = p_true0;
      t_running0 = s.truth.time_ns;
    }
    ++e.ticks_running;
    e.distance += (s.truth.position - p_prev).norm();
    p_prev = s.truth.position;
    const Quat dq = s.truth.orientation.conjugate() * b.orientation;
    const Vec3 err_rot = quat_log(dq);
    e.tilt_error_max = std::max(e.tilt_error_max, std::hypot(err_rot.x(), err_rot.y()));
    if (static_cast<double>(s.truth.time_ns - t_running0) * kNsToS >= skip_s) {
      const double dv = (b.velocity - s.truth.velocity_base).norm();
      sum_v2 += dv * dv;
      ++n_v;
      e.velocity_max = std::max(e.velocity_max, dv);
    }
    e.position_drift = (b.position - p_est0) - (s.truth.position - p_true0);
    e.yaw_error_end = std::remainder(yaw_of(b.orientation) - yaw_of(s.truth.orientation), 2 * M_PI);
  }
  e.velocity_rms = n_v > 0 ? std::sqrt(sum_v2 / static_cast<double>(n_v)) : 0.0;
  return e;
}

}  // namespace legato::test
