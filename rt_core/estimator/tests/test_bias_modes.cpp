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
  std::uint64_t sole_updates = 0;
};

// Standing robot; 2 s after initialisation the x gyro bias steps by 3e-4 rad/s. The accelerometer
// has a 0.05 m/s^2 bias on z, which standing still makes observable.
BiasRun run(BiasMode mode, const Vec3& gyro_step = Vec3(3e-4, 0.0, 0.0), bool flat_soles = false,
            double seconds = 60.0, double gyro_random_walk = 1e-5) {
  sim::SimulatorSpec s = test::hyq_walk(100.0, 0.0);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.accel_bias_offset = Vec3(0.0, 0.0, 0.05);
  s.gyro_bias_step = gyro_step;
  s.gyro_bias_step_time_s = 4.0;
  s.seed = 21;
  EstimatorParams p = test::hyq().estimator;
  p.bias_mode = mode;
  p.imu.gyro_bias_random_walk = flat_soles ? 1e-4 : gyro_random_walk;
  // The soles' rate as a simulated standing robot gives it (no compliance): 0.01 rad/s.
  p.leg_odometry.sole_rate_sigma = 0.01;
  p.imu.accel_bias_random_walk = 1e-4;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  // The estimator may take each lower leg's frame as a flat sole: standing still, it does not
  // turn (the simulator's feet are points that stay put), which is all the soles' rate needs.
  RobotModel model = test::hyq().robot;
  for (int l = 0; l < model.num_legs; ++l)
    model.legs[static_cast<std::size_t>(l)].flat_foot = flat_soles;
  Estimator est(model, p);
  BiasRun r;
  bool init_seen = false;
  sim::SimSample last;
  test::run_scenario(est, simulator, seconds, 0.0,
                     [&](const sim::SimSample& smp, const Estimator& e) {
                       if (!init_seen && e.status() == EstimatorStatus::kRunning) {
                         init_seen = true;
                         r.gyro_bias_after_init = e.posterior().x.gyro_bias;
                       }
                       last = smp;
                     });
  r.sole_updates = est.counters().sole_updates;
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

TEST(BiasModes, FlatSolesMeasureTheYawRateBias) {
  // A yaw-rate bias that steps after start-up: standing on point feet, leg odometry sees it only
  // through the lever arm of w x x_f; flat soles that do not turn measure the whole rate
  // (w + A qdot = 0, Estimator::measure_sole_rate), so the estimated bias follows the step.
  const Vec3 step(0.0, 0.0, 4e-4);
  // (The point-feet run is given the same, faster bias random walk below.)
  const BiasRun point = run(BiasMode::kEstimate, step, false, 30.0, 1e-4);
  const BiasRun flat = run(BiasMode::kEstimate, step, true, 30.0);
  EXPECT_EQ(point.sole_updates, 0u);
  EXPECT_GT(flat.sole_updates, 10000u);
  const double err_point = std::abs(point.gyro_bias_end.z() - point.true_gyro_bias_end.z());
  const double err_flat = std::abs(flat.gyro_bias_end.z() - flat.true_gyro_bias_end.z());
  EXPECT_LT(err_flat, 5e-5);
  EXPECT_LT(err_flat, 0.25 * err_point);
  std::printf("yaw-rate bias error after a 4e-4 rad/s step: point feet %.2e, flat soles %.2e\n",
              err_point, err_flat);
  // Held biases ignore the soles' measurement.
  const BiasRun held = run(BiasMode::kHold, step, true, 10.0);
  EXPECT_EQ(held.sole_updates, 0u);
  EXPECT_EQ(held.gyro_bias_end, held.gyro_bias_after_init);
}

}  // namespace
}  // namespace legato
