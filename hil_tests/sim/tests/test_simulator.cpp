// The simulated robot against its own ground truth: the IMU integrates to the true motion within
// its noise, the legs' kinematics agree with the estimator's when the model errors are off, and
// the scenarios are the paper's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "legato/config/load_config.hpp"
#include "legato/estimator/kinematics.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/scenarios.hpp"
#include "legato/sim/standing_pose.hpp"
#include "legato/sim/world.hpp"

namespace legato::sim {
namespace {

const config::LegatoConfig& hyq() {
  static const config::LegatoConfig cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/hyq.yaml"));
  return cfg;
}

/// exp1's first seconds of trotting, with `imu`, the model errors and (unless asked) the
/// touchdown vibration off.
SimulatorSpec exp1_spec(const ImuProfile& imu, const World& world, bool vibration = false) {
  Scenario sc;
  EXPECT_TRUE(make_scenario("exp1", standing_height(hyq().robot, hyq().nominal_q), 0.0, sc));
  SimulatorSpec s;
  s.motion = sc.motion;
  s.motion.world = &world;
  s.gait = sc.gait;
  s.imu = imu;
  s.errors = LegErrors::none();
  if (!vibration) s.vibration = ImpactVibration::none();
  return s;
}

struct StrapdownError {
  double attitude = 0.0;  // rad
  double velocity = 0.0;  // m/s
  double position = 0.0;  // m
};

/// Integrates the IMU from the true initial state from t = 3 s (gait starting) for `seconds`,
/// removing the true biases, and returns the final errors against the truth.
StrapdownError integrate(const ImuProfile& imu, double seconds, bool vibration = false) {
  const World world(lab_arena());
  RobotSimulator sim(hyq().robot, hyq().nominal_q, exp1_spec(imu, world, vibration));
  for (int k = 0; k < 3000; ++k) sim.step();
  SimSample prev = sim.step();
  Mat3 R = prev.truth.imu_orientation.toRotationMatrix();
  Vec3 v = R * prev.truth.imu_velocity, p = prev.truth.imu_position;
  const Vec3 g(0, 0, -9.80665);
  const double dt = 1e-3;
  const long n = std::lround(seconds * 1000.0);
  for (long k = 0; k < n; ++k) {
    const SimSample cur = sim.step();
    const Vec3 w0 = prev.imu.angular_rate - prev.truth.gyro_bias;
    const Vec3 w1 = cur.imu.angular_rate - cur.truth.gyro_bias;
    const Vec3 f0 = prev.imu.specific_force - prev.truth.accel_bias;
    const Vec3 f1 = cur.imu.specific_force - cur.truth.accel_bias;
    // Trapezoid in velocity and position, mid-point rotation.
    const Mat3 R1 = R * quat_exp(0.5 * (w0 + w1) * dt).toRotationMatrix();
    const Vec3 a0 = R * f0 + g, a1 = R1 * f1 + g;
    p += v * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    R = R1;
    prev = cur;
  }
  StrapdownError e;
  const Mat3 Rt = prev.truth.imu_orientation.toRotationMatrix();
  e.attitude = quat_log(Quat(Rt.transpose() * R)).norm();
  e.velocity = (v - Rt * prev.truth.imu_velocity).norm();
  e.position = (p - prev.truth.imu_position).norm();
  return e;
}

TEST(SimulatedImu, IdealIntegratesToTheTruth) {
  const StrapdownError e = integrate(ideal_profile(), 10.0);
  std::printf("ideal IMU, 10 s strapdown: attitude %.2e rad, velocity %.2e m/s, position %.2e m\n",
              e.attitude, e.velocity, e.position);
  EXPECT_LT(e.attitude, 1e-5);
  EXPECT_LT(e.velocity, 2e-4);
  EXPECT_LT(e.position, 1e-3);
}

TEST(SimulatedImu, TouchdownVibrationIsVibrationNotMotion) {
  // Some 60 touchdowns of 3 m/s^2 and 0.05 rad/s in 10 s: integrated, they leave the IMU where
  // the truth is (the bumps start and end at rest, in place).
  const StrapdownError e = integrate(ideal_profile(), 10.0, true);
  std::printf(
      "ideal IMU with vibration, 10 s: attitude %.2e rad, velocity %.2e m/s, position "
      "%.2e m\n",
      e.attitude, e.velocity, e.position);
  EXPECT_LT(e.attitude, 1e-5);
  EXPECT_LT(e.velocity, 1e-4);
  EXPECT_LT(e.position, 1e-3);
}

TEST(SimulatedImu, NoisyIntegratesToTheTruthWithinItsNoise) {
  // The MEMS white noise only (biases are removed with their true values): after T seconds the
  // attitude error is a random walk of ARW sqrt(T) per axis, the velocity one of VRW sqrt(T) plus
  // g times the attitude error integrated.
  ImuProfile imu{};
  imu.gyro_noise_density = mems_profile().gyro_noise_density;
  imu.accel_noise_density = mems_profile().accel_noise_density;
  const double T = 10.0;
  const StrapdownError e = integrate(imu, T);
  const double att_sigma = imu.gyro_noise_density * std::sqrt(T);  // per axis
  const double vel_sigma =
      imu.accel_noise_density * std::sqrt(T) + 9.81 * att_sigma * T / std::sqrt(3.0);
  std::printf(
      "MEMS noise, 10 s: attitude %.2e rad (1-sigma/axis %.2e), velocity %.2e m/s "
      "(%.2e)\n",
      e.attitude, att_sigma, e.velocity, vel_sigma);
  EXPECT_LT(e.attitude, 4.0 * std::sqrt(3.0) * att_sigma);
  EXPECT_GT(e.attitude, 0.05 * att_sigma);  // the noise is really there
  EXPECT_LT(e.velocity, 4.0 * std::sqrt(3.0) * vel_sigma);
}

TEST(SimulatedLegs, KinematicsAgreeWithTheEstimatorsWhenErrorsAreOff) {
  // Point feet (no rolling) and no model errors: the estimator's forward kinematics of the
  // encoder readings put every stance foot at one fixed world point.
  const World world(lab_arena());
  SimulatorSpec s = exp1_spec(ideal_profile(), world);
  s.rolling_feet = false;
  RobotSimulator sim(hyq().robot, hyq().nominal_q, s);
  const RobotModel& m = hyq().robot;
  std::array<Vec3, kMaxLegs> anchor{};
  std::array<bool, kMaxLegs> was{};
  double worst = 0.0, worst_velocity = 0.0;
  int stances = 0;
  LegKinematics k;
  for (int t = 0; t < 8000; ++t) {
    const SimSample& smp = sim.step();
    const Mat3 R = smp.truth.orientation.toRotationMatrix();
    for (int l = 0; l < m.num_legs; ++l) {
      const auto lu = static_cast<std::size_t>(l);
      const LegModel& leg = m.legs[lu];
      LegJointVec q = LegJointVec::Zero(), qd = LegJointVec::Zero();
      for (int j = 0; j < leg.num_joints; ++j) {
        const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
        q[j] = jm.sign * smp.joints.legs[lu].position[j] + jm.offset;
        qd[j] = jm.sign * smp.joints.legs[lu].velocity[j];
      }
      leg_forward_kinematics(leg, q, k);
      const Vec3 foot_w = smp.truth.position + R * k.foot_position;
      const bool stance = smp.truth.stance[lu];
      if (stance && !was[lu]) {
        anchor[lu] = foot_w;
        ++stances;
      }
      if (stance && was[lu]) {
        worst = std::max(worst, (foot_w - anchor[lu]).norm());
        // Stance: J qd = -(v + w x x_f) in the base frame.
        const Vec3 v = smp.truth.velocity_base, w = smp.truth.angular_velocity_base;
        worst_velocity =
            std::max(worst_velocity, (k.foot_jacobian * qd + v + w.cross(k.foot_position)).norm());
      }
      was[lu] = stance;
    }
  }
  std::printf("stance feet: %d, largest motion %.2e m, largest velocity residual %.2e m/s\n",
              stances, worst, worst_velocity);
  EXPECT_GT(stances, 30);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_velocity, 1e-4);
}

TEST(Scenarios, Experiment1IsTheLabRunOfThePaper) {
  Scenario sc;
  ASSERT_TRUE(make_scenario("exp1", 0.6, 0.0, sc));
  EXPECT_DOUBLE_EQ(sc.duration_s, 29 * 60.0);
  const BaseMotion motion(sc.motion);
  // Distance over the full run (paper: about 400 m), and the turning points at the target
  // lines: 1.5 m for the first five cycles, then 1.6 m.
  double distance = 0.0, max_x = 0.0, max_x_cycle6 = 0.0;
  Vec3 last = motion.pose(0.0).position;
  for (double t = 0.1; t <= sc.duration_s; t += 0.1) {
    const Vec3 p = motion.pose(t).position;
    distance += (p - last).head<2>().norm();
    last = p;
    if (t < 60.0) max_x = std::max(max_x, p.x());
    // A cycle is 14 s at first (1.5 m at 0.3 m/s each way, 2 s pauses) after 3 s of standing:
    // cycles 5 to 9 (73 s to 143 s) go to the second line.
    if (t > 100.0 && t < 120.0) max_x_cycle6 = std::max(max_x_cycle6, p.x());
  }
  std::printf("exp1: %.0f m in %.0f s, first target %.4f m, cycles 5-9 %.4f m\n", distance,
              sc.duration_s, max_x, max_x_cycle6);
  EXPECT_NEAR(distance, 400.0, 30.0);
  EXPECT_NEAR(max_x, 1.5, 1e-6);
  EXPECT_NEAR(max_x_cycle6, 1.6, 1e-6);
}

TEST(Scenarios, Experiment2LogsFollowTableIII) {
  const struct {
    const char* name;
    const char* gait;
    double duration, rpm, length;
  } table[] = {{"log1", "crawl", 869, 5, 20},
               {"log2", "crawl", 675, 5, 20},
               {"log3", "trot", 313, 15, 20},
               {"log4", "trot", 330, 10, 20},
               {"log5", "trot", 469, 10, 7}};
  for (const auto& row : table) {
    Scenario sc;
    ASSERT_TRUE(make_scenario(row.name, 0.6, 0.0, sc)) << row.name;
    EXPECT_EQ(sc.gait_name, row.gait) << row.name;
    EXPECT_DOUBLE_EQ(sc.duration_s, row.duration) << row.name;
    EXPECT_DOUBLE_EQ(sc.lidar_rpm, row.rpm) << row.name;
    EXPECT_NEAR(sc.world.x_max - sc.world.x_min, row.length, 1e-9) << row.name;
    EXPECT_NEAR(sc.world.y_max - sc.world.y_min, 5.0, 1e-9) << row.name;
    EXPECT_FALSE(sc.world.ramps.empty()) << row.name;
    // The plan stays inside the arena and climbs the ramp.
    const World world(sc.world);
    BaseMotionSpec ms = sc.motion;
    ms.world = &world;
    const BaseMotion motion(ms);
    double x_min = 1e9, x_max = -1e9, z_max = -1e9;
    for (double t = 0.0; t <= sc.duration_s; t += 0.5) {
      const Vec3 p = motion.pose(t).position;
      x_min = std::min(x_min, p.x());
      x_max = std::max(x_max, p.x());
      z_max = std::max(z_max, p.z() - sc.motion.start_position.z());
    }
    EXPECT_GT(x_min, sc.world.x_min + 0.5) << row.name;
    EXPECT_LT(x_max, sc.world.x_max - 1.0) << row.name;
    EXPECT_GT(z_max, 0.15) << row.name;  // on the 0.2 m platform
  }
  Scenario unknown;
  EXPECT_FALSE(make_scenario("log6", 0.6, 0.0, unknown));
}

TEST(Scenarios, CrawlKeepsThreeFeetDown) {
  Scenario sc;
  ASSERT_TRUE(make_scenario("log1", standing_height(hyq().robot, hyq().nominal_q), 0.0, sc));
  const World world(sc.world);
  SimulatorSpec s;
  s.motion = sc.motion;
  s.motion.world = &world;
  s.gait = sc.gait;
  s.imu = ideal_profile();
  RobotSimulator sim(hyq().robot, hyq().nominal_q, s);
  int min_stance = 4;
  for (int k = 0; k < 12000; ++k) {
    const SimSample& smp = sim.step();
    int n = 0;
    for (int l = 0; l < 4; ++l) n += smp.truth.stance[static_cast<std::size_t>(l)] ? 1 : 0;
    if (k > 6000) min_stance = std::min(min_stance, n);
  }
  EXPECT_EQ(min_stance, 3);
}

}  // namespace
}  // namespace legato::sim
