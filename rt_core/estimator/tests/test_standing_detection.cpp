// The start-up window of a robot that balances (InitParams::standing = feet): standing is what the
// feet say (all loaded, their distances unchanged), not an IMU still to max_accel_std.
#include <gtest/gtest.h>

#include "support/scenario.hpp"

namespace legato {
namespace {

struct Start {
  double running_at_s = -1.0;  // since the first sample, when the estimator first ran; -1: never
  std::uint64_t restarts = 0;
};

/// HyQ standing for `stand_s`, then trotting at 0.5 m/s, on a MEMS IMU. The accelerometer test is
/// set below the MEMS noise (1e-4 m/s^2), as a swaying robot's accelerations would exceed it.
Start run(StandingDetection standing, double stand_s) {
  sim::SimulatorSpec s = test::hyq_walk(stand_s, 0.5);
  s.imu = sim::mems_profile();
  s.seed = 5;
  EstimatorParams p = test::hyq().estimator;
  p.init.standing = standing;
  p.init.max_accel_std = 1e-4;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  Estimator est(test::hyq().robot, p);
  Start r;
  TimeNs t0 = -1;
  test::run_scenario(est, simulator, 8.0, 0.0, [&](const sim::SimSample& smp, const Estimator& e) {
    if (t0 < 0) t0 = smp.truth.time_ns;
    if (r.running_at_s < 0.0 && e.status() == EstimatorStatus::kRunning) {
      r.running_at_s = static_cast<double>(smp.truth.time_ns - t0) * kNsToS;
    }
  });
  r.restarts = est.counters().init_restarts;
  return r;
}

TEST(StandingDetection, TheFeetSayStandingWhenTheImuIsNeverStill) {
  // Standing 4 s: the IMU test refuses every window, the feet take the first one.
  const Start imu = run(StandingDetection::kImu, 4.0);
  const Start feet = run(StandingDetection::kFeet, 4.0);
  EXPECT_LT(imu.running_at_s, 0.0) << "the IMU test passed a window it should refuse";
  EXPECT_GT(imu.restarts, 0u);
  ASSERT_GT(feet.running_at_s, 0.0);
  EXPECT_LT(feet.running_at_s, 2.2);  // the 2 s window from the first tick
  EXPECT_EQ(feet.restarts, 0u);
  std::printf("started at %.3f s from the feet (the IMU test: never, %llu restarts)\n",
              feet.running_at_s, static_cast<unsigned long long>(imu.restarts));
}

TEST(StandingDetection, AWalkIsNotStanding) {
  // Trotting from the start: a foot is lifted in every 2 s, so no window completes.
  const Start walk = run(StandingDetection::kFeet, 0.0);
  EXPECT_LT(walk.running_at_s, 0.0) << "started at " << walk.running_at_s << " s while trotting";
  EXPECT_GT(walk.restarts, 5u);
}

}  // namespace
}  // namespace legato
