// Bad input never crashes and never corrupts the state: it is refused, counted and flagged.
#include <gtest/gtest.h>

#include <limits>

#include "support/scenario.hpp"

namespace legato {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A running estimator fed 5 s of standing-then-walking; returns the simulator for more samples.
struct Fixture {
  sim::SimulatorSpec spec = [] {
    sim::SimulatorSpec s = test::hyq_walk(3.0, 0.3);
    s.imu = sim::mems_profile();
    s.joints = {1e-4, 5e-3, 0.5};
    return s;
  }();
  sim::RobotSimulator simulator{test::hyq().robot, test::hyq().nominal_q, spec};
  Estimator est{test::hyq().robot, test::hyq().estimator};
  sim::SimSample last{};
  Fixture() {
    for (int k = 0; k < 5000; ++k) feed(simulator.step());
  }
  void feed(const sim::SimSample& s) {
    last = s;
    est.tick(s.imu, s.joints);
  }
};

void expect_same_state(const FilterState& a, const FilterState& b) {
  EXPECT_EQ(a.time_ns, b.time_ns);
  EXPECT_EQ(a.x.position, b.x.position);
  EXPECT_EQ(a.x.velocity, b.x.velocity);
  EXPECT_EQ(a.x.orientation.coeffs(), b.x.orientation.coeffs());
  EXPECT_EQ(a.P, b.P);
}

TEST(BadInput, NonFiniteImuIsRefusedAndStateUnchanged) {
  Fixture f;
  ASSERT_EQ(f.est.status(), EstimatorStatus::kRunning);
  const FilterState before = f.est.posterior();
  sim::SimSample s = f.simulator.step();
  s.imu.specific_force.y() = kNaN;
  const BaseStateEstimate& out = f.est.tick(s.imu, s.joints);
  EXPECT_TRUE(out.flags & kFlagImuRefused);
  EXPECT_EQ(f.est.counters().imu_refused_non_finite, 1u);
  expect_same_state(f.est.posterior(), before);
  s.imu.specific_force.y() = 0.0;
  s.imu.angular_rate.x() = std::numeric_limits<double>::infinity();
  f.est.tick(s.imu, s.joints);
  EXPECT_EQ(f.est.counters().imu_refused_non_finite, 2u);
  expect_same_state(f.est.posterior(), before);
}

TEST(BadInput, ImplausibleImuValuesAreRefused) {
  // Finite but absurd (a corrupt frame): 1e200 m/s^2 would poison P for good.
  Fixture f;
  const FilterState before = f.est.posterior();
  sim::SimSample s = f.simulator.step();
  s.imu.specific_force.x() = 1e200;
  EXPECT_TRUE(f.est.tick(s.imu, s.joints).flags & kFlagImuRefused);
  s.imu.specific_force.x() = 0.0;
  s.imu.angular_rate.z() = 100.0;  // rad/s, beyond the 35 rad/s limit
  EXPECT_TRUE(f.est.tick(s.imu, s.joints).flags & kFlagImuRefused);
  EXPECT_EQ(f.est.counters().imu_refused_out_of_range, 2u);
  expect_same_state(f.est.posterior(), before);
}

TEST(BadInput, OverflowingTimestampsAreRefused) {
  Fixture f;
  const FilterState before = f.est.posterior();
  ImuSample absurd = f.last.imu;
  absurd.time_ns = std::numeric_limits<TimeNs>::min();  // b - a overflows
  f.est.tick(absurd, f.last.joints);
  EXPECT_EQ(f.est.counters().imu_refused_not_monotonic, 1u);
  expect_same_state(f.est.posterior(), before);
}

TEST(BadInput, DuplicateAndBackwardTimestampsAreRefused) {
  Fixture f;
  const FilterState before = f.est.posterior();
  const BaseStateEstimate& out = f.est.tick(f.last.imu, f.last.joints);  // same sample again
  EXPECT_TRUE(out.flags & kFlagImuRefused);
  ImuSample back = f.last.imu;
  back.time_ns -= 5'000'000;
  f.est.tick(back, f.last.joints);
  EXPECT_EQ(f.est.counters().imu_refused_not_monotonic, 2u);
  expect_same_state(f.est.posterior(), before);
  // The next good sample is integrated normally.
  f.feed(f.simulator.step());
  EXPECT_FALSE(f.est.predicted().flags & kFlagImuRefused);
  EXPECT_GT(f.est.posterior().time_ns, before.time_ns);
}

TEST(BadInput, MissingSamplesAreIntegratedWithTheirTrueDt) {
  Fixture f;
  // Drop 20 ms of IMU samples (while walking); the next one integrates dt = 21 ms.
  for (int k = 0; k < 20; ++k) f.simulator.step();
  f.feed(f.simulator.step());
  EXPECT_TRUE(f.est.predicted().flags & kFlagImuGap);
  EXPECT_EQ(f.est.counters().imu_late, 1u);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    f.feed(f.simulator.step());
    worst =
        std::max(worst, (f.est.posterior_estimate().velocity - f.last.truth.velocity_base).norm());
  }
  EXPECT_LT(worst, 0.03);
  // Far beyond max_dt (clock jump): not integrated, re-anchored and counted.
  for (int k = 0; k < 200; ++k) f.simulator.step();
  f.feed(f.simulator.step());
  EXPECT_EQ(f.est.counters().imu_gap_too_long, 1u);
  EXPECT_TRUE(f.est.predicted().flags & kFlagImuGap);
}

TEST(BadInput, NonFiniteOrStaleLegsAreLeftOut) {
  Fixture f;
  const std::uint64_t updates_before = f.est.counters().lo_updates;
  for (int k = 0; k < 100; ++k) {
    sim::SimSample s = f.simulator.step();
    s.joints.legs[0].torque[1] = kNaN;  // LF: garbage
    s.joints.legs[1].valid = false;     // RF: stale
    f.feed(s);
    EXPECT_FALSE(f.est.feet()[0].valid);
    EXPECT_FALSE(f.est.feet()[1].valid);
  }
  EXPECT_EQ(f.est.counters().legs_refused_non_finite, 100u);
  EXPECT_EQ(f.est.counters().legs_stale, 100u);
  // The other legs still give leg odometry while they stand.
  EXPECT_GT(f.est.counters().lo_updates, updates_before + 20);
  EXPECT_TRUE(f.est.posterior().P.allFinite());
  EXPECT_TRUE(f.est.posterior().x.position.allFinite());
}

TEST(BadInput, AllLegsStalePredictsOnImuAlone) {
  Fixture f;
  const std::uint64_t updates_before = f.est.counters().lo_updates;
  for (int k = 0; k < 50; ++k) {
    sim::SimSample s = f.simulator.step();
    for (auto& leg : s.joints.legs) leg.valid = false;
    f.feed(s);
  }
  EXPECT_EQ(f.est.counters().lo_updates, updates_before);
  EXPECT_EQ(f.est.counters().lo_too_few_stance_legs, 50u);
  EXPECT_TRUE(f.est.predicted().flags & kFlagNoLegOdometry);
  EXPECT_LT((f.est.posterior_estimate().velocity - f.last.truth.velocity_base).norm(), 0.05);
}

}  // namespace
}  // namespace legato
