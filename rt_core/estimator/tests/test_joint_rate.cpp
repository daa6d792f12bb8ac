// Joint velocities from differentiated encoder positions (leg_odometry.joint_velocity_source:
// differentiated): the difference of two readings, the low-pass, held readings, a restart after
// a stale leg; and leg odometry on the simulated trot with them, against the drives' velocities.
#include <gtest/gtest.h>

#include <cmath>

#include "legato/estimator/estimator.hpp"
#include "legato/estimator/joint_rate.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

TEST(JointRate, BackwardDifferenceHeldReadingsAndReset) {
  JointRateDifferentiator d(0.0);
  LegJointVec q = LegJointVec::Zero(), rate;
  EXPECT_FALSE(d.update(1, q, 1'000'000'000, rate));  // a first reading has no rate
  q[0] = 0.01;
  q[2] = -0.02;
  ASSERT_TRUE(d.update(1, q, 1'010'000'000, rate));  // 10 ms later
  EXPECT_NEAR(rate[0], 1.0, 1e-12);
  EXPECT_NEAR(rate[2], -2.0, 1e-12);
  // The same reading held over the next ticks (joints slower than the IMU) keeps its rate.
  ASSERT_TRUE(d.update(1, q, 1'010'000'000, rate));
  EXPECT_NEAR(rate[0], 1.0, 1e-12);
  // Another leg is independent of this one.
  EXPECT_FALSE(d.update(0, q, 1'010'000'000, rate));
  d.reset(1);
  EXPECT_FALSE(d.update(1, q, 1'020'000'000, rate));
}

TEST(JointRate, TheLowPassFollowsAStepWithItsTimeConstant) {
  const double tau = 0.02, dt = 0.001;
  JointRateDifferentiator d(tau);
  LegJointVec q = LegJointVec::Zero(), rate;
  TimeNs t = 0;
  d.update(0, q, t, rate);
  // A joint at rest, then turning at 1 rad/s: after one time constant the rate is at 1 - 1/e.
  d.update(0, q, t += 1'000'000, rate);
  EXPECT_EQ(rate[0], 0.0);
  const int n = static_cast<int>(std::lround(tau / dt));
  for (int k = 0; k < n; ++k) {
    q[0] += 1.0 * dt;
    d.update(0, q, t += 1'000'000, rate);
  }
  // The discrete filter's step response: 1 - (tau / (tau + dt))^n.
  EXPECT_NEAR(rate[0], 1.0 - std::pow(tau / (tau + dt), n), 1e-9);
  EXPECT_NEAR(rate[0], 1.0 - std::exp(-1.0), 0.01);
}

/// Velocity RMS (m/s) of a 12 s trot at 0.5 m/s with the given source; the drives report their
/// velocities with noise and the encoders their positions with a fine quantum (hyq_walk: ideal
/// legs; joints as the simulator's HyQ sensors).
double velocity_rms(JointVelocitySource source, double filter_s) {
  EstimatorParams p = test::hyq().estimator;
  p.leg_odometry.joint_velocity_source = source;
  p.leg_odometry.joint_velocity_filter_s = filter_s;
  Estimator est(test::hyq().robot, p);
  sim::SimulatorSpec spec = test::hyq_walk(3, 0.5);
  spec.joints = sim::hyq_joint_sensors();
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, spec);
  return test::run_scenario(est, simulator, 12.0, 3.0).velocity_rms;
}

TEST(JointRate, LegOdometryWithDifferentiatedPositionsTracksTheTrot) {
  const double drives = velocity_rms(JointVelocitySource::kDrives, 0.0);
  const double raw = velocity_rms(JointVelocitySource::kDifferentiated, 0.0);
  const double filtered = velocity_rms(JointVelocitySource::kDifferentiated, 0.005);
  std::printf(
      "velocity RMS: drives %.4f, differentiated %.4f, differentiated + 5 ms low-pass "
      "%.4f m/s\n",
      drives, raw, filtered);
  EXPECT_LT(raw, 0.1);
  EXPECT_LT(filtered, 0.1);
  EXPECT_LT(filtered, 2.0 * drives + 0.02);
}

TEST(JointRate, TheForcedUpdateLimitIsInSeconds) {
  EstimatorParams p = test::hyq().estimator;
  EXPECT_EQ(Estimator(test::hyq().robot, p).max_leg_odometry_refusals(), 50);  // 0.05 s at 1 kHz
  p.nominal_dt_s = 0.01;
  EXPECT_EQ(Estimator(test::hyq().robot, p).max_leg_odometry_refusals(), 5);  // at 100 Hz
  p.gating.max_refused_s = 0.001;
  EXPECT_EQ(Estimator(test::hyq().robot, p).max_leg_odometry_refusals(), 1);  // at least one
}

}  // namespace
}  // namespace legato
