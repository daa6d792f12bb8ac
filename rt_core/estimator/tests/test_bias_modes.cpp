// Initialisation while standing, then biases held or estimated: the two modes must really differ
// (in Pronto the flag does nothing).
#include <gtest/gtest.h>

#include "support/scenario.hpp"

namespace legato {
namespace {

struct BiasRun {
  Vec3 gyro_bias_after_init = Vec3::Zero();
  Vec3 gyro_bias_end = Vec3::Zero();
  Vec3 accel_bias_end = Vec3::Zero();
  Vec3 true_gyro_bias_end = Vec3::Zero();
  Vec3 true_accel_bias_end = Vec3::Zero();
  double tilt_error_end = 0.0;
};

// Standing robot; 2 s after initialisation the x gyro bias steps by 3e-4 rad/s. The accelerometer
// has a 0.05 m/s^2 bias on z, which standing still makes observable.
BiasRun run(BiasMode mode) {
  sim::SimulatorSpec s = test::hyq_walk(100.0, 0.0);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.accel_bias_offset = Vec3(0.0, 0.0, 0.05);
  s.gyro_bias_step = Vec3(3e-4, 0.0, 0.0);
  s.gyro_bias_step_time_s = 4.0;
  s.seed = 21;
  EstimatorParams p = test::hyq().estimator;
  p.bias_mode = mode;
  p.imu.gyro_bias_random_walk = 1e-5;
  p.imu.accel_bias_random_walk = 1e-4;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  Estimator est(test::hyq().robot, p);
  BiasRun r;
  bool init_seen = false;
  sim::SimSample last;
  test::run_scenario(est, simulator, 60.0, 0.0, [&](const sim::SimSample& smp, const Estimator& e) {
    if (!init_seen && e.status() == EstimatorStatus::kRunning) {
      init_seen = true;
      r.gyro_bias_after_init = e.posterior().x.gyro_bias;
    }
    last = smp;
  });
  r.gyro_bias_end = est.posterior().x.gyro_bias;
  r.accel_bias_end = est.posterior().x.accel_bias;
  r.true_gyro_bias_end = last.truth.gyro_bias;
  r.true_accel_bias_end = last.truth.accel_bias;
  const Vec3 e = quat_log(last.truth.imu_orientation.conjugate() * est.posterior().x.orientation);
  r.tilt_error_end = std::hypot(e.x(), e.y());
  return r;
}

TEST(BiasModes, InitialisationEstimatesGyroBiasWhileStanding) {
  const BiasRun h = run(BiasMode::kHold);
  // Over the 2 s window the mean of white noise of density 8.7e-5 rad/s/sqrt(Hz) has 6.2e-5 rad/s
  // per axis (1 sigma), 1.1e-4 rad/s in norm: allow 2e-4. (Before the step at 4 s.)
  EXPECT_LT((h.gyro_bias_after_init - (h.true_gyro_bias_end - Vec3(3e-4, 0, 0))).norm(), 2e-4);
}

TEST(BiasModes, HoldKeepsBiasesEstimateTracksThem) {
  const BiasRun h = run(BiasMode::kHold);
  const BiasRun e = run(BiasMode::kEstimate);
  // Held: bit for bit what initialisation found; the accelerometer bias stays zero.
  EXPECT_EQ(h.gyro_bias_end, h.gyro_bias_after_init);
  EXPECT_EQ(h.accel_bias_end, Vec3::Zero());
  // Estimated: the z accelerometer bias and the stepped x gyro bias are found.
  EXPECT_NEAR(e.accel_bias_end.z(), e.true_accel_bias_end.z(), 0.005);
  EXPECT_NEAR(e.gyro_bias_end.x(), e.true_gyro_bias_end.x(), 5e-5);
  EXPECT_GT(std::abs(e.gyro_bias_end.x() - e.gyro_bias_after_init.x()), 2e-4);
  std::printf("tilt error at the end: hold %.5f rad, estimate %.5f rad\n", h.tilt_error_end,
              e.tilt_error_end);
}

}  // namespace
}  // namespace legato
