// The legs' error sources on by default make IMU-leg-odometry drift Z-dominated, as on the real
// robot (paper Table II); with them off the same run drifts far less. Same seed, same noise.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato::sim {
namespace {

eval::DdtResult run(const LegErrors& errors) {
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR) + "/config/hyq.yaml");
  SimulatorSpec s;
  s.motion.start_position = Vec3(0, 0, standing_height(cfg.robot, cfg.nominal_q));
  s.motion.forward_speed = 0.4;
  s.imu = mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.errors = errors;
  RobotSimulator simulator(cfg.robot, cfg.nominal_q, s);
  Estimator est(cfg.robot, cfg.estimator);
  std::vector<eval::PosePoint> e, t;
  for (long k = 0; k < 90000; ++k) {
    const SimSample& smp = simulator.step();
    const BaseStateEstimate& p = est.tick(smp.imu, smp.joints);
    if (p.status != EstimatorStatus::kRunning || k % 10 != 0) continue;
    e.push_back({p.time_ns, p.position, p.orientation});
    t.push_back({smp.truth.time_ns, smp.truth.position, smp.truth.orientation});
  }
  return eval::drift_per_distance_traveled(e, t);
}

TEST(LegErrors, DefaultErrorsGiveZDominatedDrift) {
  const eval::DdtResult with = run(LegErrors{});
  const eval::DdtResult without = run(LegErrors::none());
  std::printf("DDT with leg errors: XYZ %.3f X %.3f Y %.3f Z %.3f; without: XYZ %.3f cm/m\n",
              with.xyz, with.x, with.y, with.z, without.xyz);
  EXPECT_GT(with.z, with.x);
  EXPECT_GT(with.z, with.y);
  EXPECT_GT(with.z, 0.5);     // cm/m: the error sources do show
  EXPECT_LT(with.xyz, 3.63);  // and stay below the paper's MEMS IMU-LO figure
  EXPECT_LT(without.xyz, 0.2 * with.xyz);
}

}  // namespace
}  // namespace legato::sim
