// The robot's error sources on by default make IMU-leg-odometry drift Z-dominated on Experiment 1,
// of the size of the real robot's (paper Table II: KVH 3.27 cm/m, Z 3.08; Microstrain 3.63, Z
// 3.47), and below those figures; with them off the same run drifts far less.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "legato/config/load_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"

namespace legato::sim {
namespace {

eval::DdtResult run(const LegErrors& errors, const ImuProfile& imu, double seconds) {
  const auto cfg = config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  Scenario sc;
  EXPECT_TRUE(make_scenario("exp1", standing_height(cfg.robot, cfg.nominal_q), 0.0, sc));
  const World world(sc.world);
  SimulatorSpec s;
  s.motion = sc.motion;
  s.motion.world = &world;
  s.gait = sc.gait;
  s.imu = imu;
  s.joints = hyq_joint_sensors();
  s.errors = errors;
  RobotSimulator simulator(cfg.robot, cfg.nominal_q, s);
  EstimatorParams p = cfg.estimator;
  p.imu.gyro_noise_density = imu.gyro_noise_density;
  p.imu.accel_noise_density = imu.accel_noise_density;
  Estimator est(cfg.robot, p);
  std::vector<eval::PosePoint> e, t;
  const long n = std::lround(seconds * 1000.0);
  for (long k = 0; k < n; ++k) {
    const SimSample& smp = simulator.step();
    const BaseStateEstimate& pub = est.tick(smp.imu, smp.joints);
    if (pub.status != EstimatorStatus::kRunning || k % 10 != 0) continue;
    e.push_back({pub.time_ns, pub.position, pub.orientation});
    t.push_back({smp.truth.time_ns, smp.truth.position, smp.truth.orientation});
  }
  return eval::drift_per_distance_traveled(e, t);
}

TEST(RobotErrors, Experiment1DriftIsZDominatedAndOfThePapersSize) {
  const struct {
    const char* name;
    ImuProfile imu;
    double paper_xyz;
  } imus[] = {{"fog", fog_profile(), 3.27}, {"mems", mems_profile(), 3.63}};
  double fog_xyz = 0.0;
  for (const auto& i : imus) {
    const eval::DdtResult with = run(LegErrors{}, i.imu, 300.0);
    if (std::string(i.name) == "fog") fog_xyz = with.xyz;
    std::printf("%s exp1 300 s: DDT XYZ %.3f (X %.3f Y %.3f Z %.3f) cm/m, yaw %.4f deg/s\n", i.name,
                with.xyz, with.x, with.y, with.z, with.yaw_drift_deg_per_s);
    EXPECT_GT(with.z, 3.0 * with.x) << i.name;
    EXPECT_GT(with.z, 3.0 * with.y) << i.name;
    EXPECT_GT(with.xyz, 0.75 * i.paper_xyz) << i.name;  // not easier than the real robot
    EXPECT_LT(with.xyz, i.paper_xyz) << i.name;         // the target of the simulator issue
  }
  const eval::DdtResult without = run(LegErrors::none(), fog_profile(), 120.0);
  std::printf("fog without robot errors: DDT XYZ %.3f cm/m\n", without.xyz);
  EXPECT_LT(without.xyz, 0.1 * fog_xyz);  // the robot's errors make the drift
}

}  // namespace
}  // namespace legato::sim
