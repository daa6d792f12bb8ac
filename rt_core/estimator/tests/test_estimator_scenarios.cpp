// The estimator on the simulated HyQ: standing still, turning in place, trotting, and a slipping
// foot. Numbers in the assertions are the acceptance criteria of the foundation issue.
#include <gtest/gtest.h>

#include <vector>

#include "support/scenario.hpp"

namespace legato {
namespace {

EstimatorParams params_for(const sim::SimulatorSpec& s, BiasMode mode) {
  EstimatorParams p = test::hyq().estimator;
  p.bias_mode = mode;
  p.imu.gyro_noise_density = std::max(s.imu.gyro_noise_density, 1e-7);
  p.imu.accel_noise_density = std::max(s.imu.accel_noise_density, 1e-5);
  p.imu.gyro_bias_random_walk = std::max(s.imu.gyro_bias_random_walk, 1e-9);
  p.imu.accel_bias_random_walk = std::max(s.imu.accel_bias_random_walk, 1e-7);
  p.leg_odometry.joint_velocity_noise = std::max(s.joints.velocity_sigma, 1e-4);
  return p;
}

TEST(EstimatorScenario, StandingSixtySecondsWithFogDriftsLessThanOneMillimetre) {
  sim::SimulatorSpec s = test::hyq_walk(70.0, 0.0);
  s.imu = sim::fog_profile();
  s.joints = {1e-4, 5e-3, 0.5};  // encoder 0.1 mrad, 5 mrad/s, 0.5 N m
  s.seed = 11;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  Estimator est(test::hyq().robot, params_for(s, BiasMode::kEstimate));
  // 2 s of initialisation, then 60 s standing.
  const test::RunErrors e = test::run_scenario(est, simulator, 62.0);
  EXPECT_NEAR(static_cast<double>(e.ticks_running), 60000.0, 5.0);
  EXPECT_LT(e.position_drift.norm(), 1e-3) << e.position_drift.transpose();
  EXPECT_LT(e.velocity_rms, 2e-3);
  EXPECT_EQ(est.counters().lo_too_few_stance_legs, 0u);
}

TEST(EstimatorScenario, TurningInPlaceAtConstantRateVelocityErrorBelowOneCmPerS) {
  sim::SimulatorSpec s = test::hyq_walk(3.0, 0.0, 0.4);  // 0.4 rad/s, trotting in place
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.seed = 12;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  Estimator est(test::hyq().robot, params_for(s, BiasMode::kHold));
  const test::RunErrors e = test::run_scenario(est, simulator, 25.0);
  EXPECT_LT(e.velocity_rms, 0.01);
  std::printf("turning: velocity rms %.4f max %.4f m/s, yaw error %.3f deg\n", e.velocity_rms,
              e.velocity_max, e.yaw_error_end * 180 / M_PI);
}

TEST(EstimatorScenario, ConstantVelocityTrotVelocityErrorBelowOneCmPerS) {
  sim::SimulatorSpec s = test::hyq_walk(3.0, 0.4);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.seed = 13;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  Estimator est(test::hyq().robot, params_for(s, BiasMode::kHold));
  const test::RunErrors e = test::run_scenario(est, simulator, 33.0);
  EXPECT_GT(e.distance, 10.0);
  EXPECT_LT(e.velocity_rms, 0.01);
  EXPECT_LT(e.velocity_max, 0.03);
  std::printf("trot: %.1f m, velocity rms %.4f max %.4f m/s, drift %.3f %% of distance\n",
              e.distance, e.velocity_rms, e.velocity_max,
              100 * e.position_drift.norm() / e.distance);
}

TEST(EstimatorScenario, RollingSphericalFeetAreCompensated) {
  // The simulated feet roll (their centres move ~8 mm per step). With the foot radius the
  // estimator works at the contact point; a model that ignores the radius under-reads the speed.
  auto run = [](double model_radius) {
    sim::SimulatorSpec s = test::hyq_walk(3.0, 0.4);
    s.imu = sim::mems_profile();
    s.joints = {1e-4, 5e-3, 0.5};
    s.seed = 15;
    sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
    RobotModel model = test::hyq().robot;
    for (auto& leg : model.legs) leg.foot_radius = model_radius;
    Estimator est(model, params_for(s, BiasMode::kHold));
    return test::run_scenario(est, simulator, 23.0);
  };
  const test::RunErrors with = run(test::hyq().robot.legs[0].foot_radius);
  const test::RunErrors without = run(0.0);
  const double drift_with = with.position_drift.norm() / with.distance;
  const double drift_without = without.position_drift.norm() / without.distance;
  std::printf("rolling feet: drift %.3f %% with the radius, %.3f %% without\n", 100 * drift_with,
              100 * drift_without);
  EXPECT_LT(drift_with, 0.002);
  EXPECT_GT(drift_without, 0.01);
  EXPECT_LT(with.velocity_rms, 0.01);
}

// Max deviation of the velocity estimate between a run with a slipping foot and the same run
// without it (same seed: identical noise).
struct SlipEffect {
  double max_velocity_deviation = 0.0;
  std::uint64_t slip_rejections = 0;
};

SlipEffect slip_effect(const Vec3& slip_velocity) {
  auto run = [&](bool slip, std::vector<Vec3>& v, std::uint64_t& rejections) {
    sim::SimulatorSpec s = test::hyq_walk(3.0, 0.4);
    s.imu = sim::mems_profile();
    s.joints = {1e-4, 5e-3, 0.5};
    s.seed = 14;
    if (slip) s.slip = {0, 0.0, 1e9, slip_velocity};  // LF slides in every stance from t = 0
    sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
    Estimator est(test::hyq().robot, params_for(s, BiasMode::kHold));
    test::run_scenario(est, simulator, 15.0, 0.0, [&](const sim::SimSample&, const Estimator& e) {
      if (e.status() == EstimatorStatus::kRunning) v.push_back(e.posterior_estimate().velocity);
    });
    rejections = est.counters().feet_slip_rejected;
  };
  std::vector<Vec3> a, b;
  std::uint64_t ra = 0, rb = 0;
  run(false, a, ra);
  run(true, b, rb);
  SlipEffect e;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    e.max_velocity_deviation = std::max(e.max_velocity_deviation, (a[i] - b[i]).norm());
  e.slip_rejections = rb - ra;
  return e;
}

// Bound on a slipping foot: if its velocity is farther than slip_gate (0.2 m/s) from the consensus
// it is dropped and has no effect; otherwise it enters the mean with its weight share w_f / sum w,
// at most 1/2 in a trot (two stance feet), so the measurement moves by at most |v_slip| / 2 and the
// filtered velocity by less (the spread raises the adaptive sigma). We assert: a slip above the
// gate changes the estimate by < 1 cm/s; one below it by < |v_slip| / 2 and less than it would
// undamped.
TEST(EstimatorScenario, SlippingFootAboveGateIsRejected) {
  const SlipEffect e = slip_effect(Vec3(-0.5, 0.0, 0.0));
  std::printf("slip 0.5 m/s: rejections %llu, max velocity deviation %.4f m/s\n",
              static_cast<unsigned long long>(e.slip_rejections), e.max_velocity_deviation);
  EXPECT_GT(e.slip_rejections, 1000u);
  EXPECT_LT(e.max_velocity_deviation, 0.01);
}

TEST(EstimatorScenario, SlippingFootBelowGateIsDownWeighted) {
  const double slip = 0.1;
  const SlipEffect e = slip_effect(Vec3(-slip, 0.0, 0.0));
  std::printf("slip 0.1 m/s: max velocity deviation %.4f m/s (bound %.3f)\n",
              e.max_velocity_deviation, slip / 2);
  EXPECT_LT(e.max_velocity_deviation, slip / 2);
}

}  // namespace
}  // namespace legato
