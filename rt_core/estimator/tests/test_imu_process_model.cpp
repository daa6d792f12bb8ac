// The IMU process model: the block-sparse covariance propagation equals the dense one; Phi equals
// the numerical Jacobian of the nominal propagation in error coordinates; integration is exact
// for constant rates.
#include <gtest/gtest.h>

#include <random>

#include "legato/estimator/ekf_update.hpp"
#include "legato/estimator/imu_process_model.hpp"

namespace legato {
namespace {

NominalState random_state(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  NominalState x;
  x.position = Vec3(n(rng), n(rng), n(rng));
  x.velocity = Vec3(n(rng), n(rng), n(rng)) * 0.5;
  x.orientation = quat_exp(Vec3(n(rng), n(rng), n(rng)));
  x.accel_bias = Vec3(n(rng), n(rng), n(rng)) * 0.05;
  x.gyro_bias = Vec3(n(rng), n(rng), n(rng)) * 0.01;
  x.lo_bias = Vec3(n(rng), n(rng), n(rng)) * 0.005;
  return x;
}

Covariance random_spd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Covariance A;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) A(i, j) = n(rng);
  return A * A.transpose() * 1e-2 + Covariance::Identity() * 1e-4;
}

ImuStepInput random_input(std::mt19937_64& rng, double dt) {
  std::normal_distribution<double> n(0.0, 1.0);
  ImuStepInput u;
  u.angular_rate = Vec3(n(rng), n(rng), n(rng));
  u.specific_force = Vec3(n(rng), n(rng), n(rng)) * 3.0 + Vec3(0, 0, 9.8);
  u.dt = dt;
  return u;
}

const Vec3 kG(0, 0, -9.80665);

TEST(ImuProcessModel, BlockSparsePropagationEqualsDense) {
  std::mt19937_64 rng(1);
  ImuNoiseParams noise;
  noise.position_random_walk = 0.01;
  noise.lo_bias_random_walk_horizontal = 5e-4;  // leg odometry's bias block takes part too
  noise.lo_bias_random_walk_vertical = 2e-3;
  for (bool estimate : {true, false}) {
    for (int trial = 0; trial < 20; ++trial) {
      const NominalState x = random_state(rng);
      const ImuStepInput u = random_input(rng, 0.001 * (1 + trial % 3));
      Covariance P1 = random_spd(rng);
      Covariance P2 = P1;
      const bool drive_lo_bias = trial % 2 == 0;
      propagate_covariance(P1, x, u, kG, noise, estimate, drive_lo_bias);
      propagate_covariance_dense(P2, x, u, kG, noise, estimate, drive_lo_bias);
      EXPECT_LT((P1 - P2).cwiseAbs().maxCoeff(), 1e-14) << "trial " << trial;
      EXPECT_EQ((P1 - P1.transpose()).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

// Error of `a` relative to `b` in the error-state convention (p, v additive; R_a = R_b
// Exp(dtheta)).
ErrorVec state_difference(const NominalState& a, const NominalState& b) {
  ErrorVec d;
  d.segment<3>(kPos) = a.position - b.position;
  d.segment<3>(kVel) = a.velocity - b.velocity;
  d.segment<3>(kAtt) = quat_log(b.orientation.conjugate() * a.orientation);
  d.segment<3>(kAccBias) = a.accel_bias - b.accel_bias;
  d.segment<3>(kGyroBias) = a.gyro_bias - b.gyro_bias;
  d.segment<3>(kLoBias) = a.lo_bias - b.lo_bias;
  return d;
}

TEST(ImuProcessModel, TransitionMatchesNumericalJacobian) {
  std::mt19937_64 rng(2);
  const double dt = 0.001;
  for (int trial = 0; trial < 10; ++trial) {
    const NominalState x = random_state(rng);
    // Raw measurements; the biases of the state are removed inside, as in the estimator.
    const ImuStepInput raw = random_input(rng, dt);
    auto step = [&](NominalState s) {
      ImuStepInput u = raw;
      u.angular_rate -= s.gyro_bias;
      u.specific_force -= s.accel_bias;
      propagate_nominal(s, u, kG);
      return s;
    };
    ImuStepInput u0 = raw;
    u0.angular_rate -= x.gyro_bias;
    u0.specific_force -= x.accel_bias;
    const Covariance F = error_transition(x, u0, kG);
    const NominalState x1 = step(x);
    Covariance Fnum;
    constexpr double eps = 1e-6;
    for (int i = 0; i < kStateDim; ++i) {
      ErrorVec d = ErrorVec::Zero();
      d(i) = eps;
      NominalState xp = x;
      Covariance dummy = Covariance::Identity();
      inject_error(xp, dummy, d);
      Fnum.col(i) = state_difference(step(xp), x1) / eps;
    }
    // Phi is first order in dt: it agrees with the exact Jacobian to O(dt^2).
    EXPECT_LT((F - Fnum).cwiseAbs().maxCoeff(), 5e-5) << "trial " << trial << "\n" << (F - Fnum);
  }
}

TEST(ImuProcessModel, ConstantRotationIntegratesExactly) {
  NominalState x;
  ImuStepInput u;
  u.angular_rate = Vec3(0.0, 0.0, 0.7);
  u.specific_force = Vec3(0, 0, 9.80665);  // at rest, rotating about the vertical
  u.dt = 0.001;
  for (int k = 0; k < 10000; ++k) propagate_nominal(x, u, kG);
  EXPECT_NEAR(quat_log(x.orientation).z(), std::remainder(7.0, 2 * M_PI), 1e-9);
  EXPECT_LT(x.position.norm(), 1e-9);
  EXPECT_LT(x.velocity.norm(), 1e-9);
}

TEST(ImuProcessModel, ProcessNoiseGrowsVelocityVarianceAsRandomWalk) {
  // At rest with P = 0, after T seconds var(v) = sigma_a^2 T and var(theta) = sigma_g^2 T.
  NominalState x;
  Covariance P = Covariance::Zero();
  ImuNoiseParams noise;
  ImuStepInput u;
  u.specific_force = Vec3(0, 0, 9.80665);
  u.dt = 0.001;
  noise.lo_bias_random_walk_horizontal = 1e-3;
  noise.lo_bias_random_walk_vertical = 5e-3;
  for (int k = 0; k < 1000; ++k) propagate_covariance(P, x, u, kG, noise, true, true);
  EXPECT_NEAR(P(kAtt, kAtt), noise.gyro_noise_density * noise.gyro_noise_density, 1e-12);
  // Tilt errors feed the horizontal velocity through g; the vertical axis sees the accel noise and
  // the integrated accel bias random walk: sigma_a^2 T + sigma_ba^2 T^3 / 3.
  const double expected_vz = noise.accel_noise_density * noise.accel_noise_density +
                             noise.accel_bias_random_walk * noise.accel_bias_random_walk / 3.0;
  EXPECT_NEAR(P(kVel + 2, kVel + 2) / expected_vz, 1.0, 1e-6);
  EXPECT_GT(P(kAccBias, kAccBias), 0.0);
  // Leg odometry's bias is a plain random walk: var = rw^2 T, across and along gravity.
  EXPECT_NEAR(P(kLoBias, kLoBias), 1e-6, 1e-15);
  EXPECT_NEAR(P(kLoBias + 2, kLoBias + 2), 25e-6, 1e-15);
  EXPECT_EQ(P(kLoBias + 2, kVel + 2), 0.0);  // unrelated to the IMU's motion
  Covariance Ph = Covariance::Zero();
  for (int k = 0; k < 1000; ++k) propagate_covariance(Ph, x, u, kG, noise, false, false);
  EXPECT_EQ(Ph(kAccBias, kAccBias), 0.0);
  EXPECT_EQ(Ph(kGyroBias, kGyroBias), 0.0);
  EXPECT_EQ(Ph(kLoBias + 2, kLoBias + 2), 0.0);  // not driven without corrections
}

}  // namespace
}  // namespace legato
