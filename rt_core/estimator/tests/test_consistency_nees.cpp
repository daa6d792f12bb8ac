// Consistency: over 100 seeded runs of a straight trot with known noise (the filter's noise model
// equal to the simulator's), the average normalised estimation error squared (NEES) of position,
// velocity and attitude lies inside the two-sided 95 % chi-squared bounds.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "support/scenario.hpp"

namespace legato {
namespace {

/// Quantile of chi-squared with k degrees of freedom (Wilson-Hilferty; < 0.1 % error for k > 100).
double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

struct Nees {
  double position = 0.0, velocity = 0.0, attitude = 0.0;
};

double nees3(const Vec3& e, const Mat3& P) { return e.dot(P.ldlt().solve(e)); }

TEST(Consistency, AverageNeesInsideChiSquaredBounds) {
  constexpr int kRuns = 100;
  constexpr double kDuration = 6.0;
  const std::array<double, 2> check_times{3.0, 6.0};
  std::array<Nees, 2> sum{};

  for (int run = 0; run < kRuns; ++run) {
    sim::SimulatorSpec s = test::hyq_walk(0.0, 0.4);
    s.motion.ramp_duration_s = 1.0;
    s.imu = sim::mems_profile();
    // Only what the filter models: white noise, turn-on bias, bias random walk (no scale factor
    // or quantisation, which it does not claim to cover).
    s.imu.gyro_scale_sigma = s.imu.accel_scale_sigma = 0.0;
    s.imu.gyro_quantum = s.imu.accel_quantum = 0.0;
    s.joints = {0.0, 5e-3, 0.5};
    s.seed = 1000 + static_cast<std::uint64_t>(run);
    sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);

    EstimatorParams p = test::hyq().estimator;
    p.bias_mode = BiasMode::kEstimate;
    p.imu.gyro_noise_density = s.imu.gyro_noise_density;
    p.imu.accel_noise_density = s.imu.accel_noise_density;
    p.imu.gyro_bias_random_walk = s.imu.gyro_bias_random_walk;
    p.imu.accel_bias_random_walk = s.imu.accel_bias_random_walk;
    p.leg_odometry.joint_velocity_noise = s.joints.velocity_sigma;
    p.leg_odometry.sigma0 = 1e-4;  // no unmodelled error in this simulation
    p.imu.position_random_walk = 0.0;
    p.leg_odometry.spread_gain = 0.0;
    p.leg_odometry.impact_sigma = 0.0;
    p.gating.chi2_3dof = 1e9;
    Estimator est(test::hyq().robot, p);

    // Start at the truth perturbed by a draw from the initial covariance.
    const sim::SimSample& s0 = simulator.step();
    Eigen::Matrix<double, kStateDim, 1> sig;
    sig << Vec3::Constant(0.01), Vec3::Constant(0.02), Vec3(0.005, 0.005, 0.002),
        Vec3::Constant(s.imu.accel_turn_on_bias), Vec3::Constant(s.imu.gyro_turn_on_bias),
        Vec3::Zero();  // leg odometry's bias: none in this simulation, and not estimated
    std::mt19937_64 rng(77 + static_cast<std::uint64_t>(run));
    std::normal_distribution<double> n(0.0, 1.0);
    ErrorVec dx0;
    for (int i = 0; i < kStateDim; ++i) dx0(i) = sig(i) * n(rng);
    FilterState x0;
    x0.time_ns = s0.truth.time_ns;
    x0.x.position = s0.truth.imu_position + dx0.segment<3>(kPos);
    x0.x.velocity = s0.truth.imu_velocity + dx0.segment<3>(kVel);
    x0.x.orientation = (s0.truth.imu_orientation * quat_exp(-dx0.segment<3>(kAtt))).normalized();
    x0.x.accel_bias = s0.truth.accel_bias + dx0.segment<3>(kAccBias);
    x0.x.gyro_bias = s0.truth.gyro_bias + dx0.segment<3>(kGyroBias);
    x0.P = sig.cwiseAbs2().asDiagonal();
    est.start_at(x0);
    est.tick(s0.imu, s0.joints);

    std::size_t next = 0;
    const long n_ticks = std::lround(kDuration * s.rate_hz);
    for (long k = 1; k <= n_ticks && next < check_times.size(); ++k) {
      const sim::SimSample& smp = simulator.step();
      est.tick(smp.imu, smp.joints);
      if (simulator.time_s() + 1e-9 < check_times[next]) continue;
      const FilterState& f = est.posterior();
      const Vec3 ep = smp.truth.imu_position - f.x.position;
      const Vec3 ev = smp.truth.imu_velocity - f.x.velocity;
      const Vec3 et = quat_log(f.x.orientation.conjugate() * smp.truth.imu_orientation);
      sum[next].position += nees3(ep, f.P.block<3, 3>(kPos, kPos));
      sum[next].velocity += nees3(ev, f.P.block<3, 3>(kVel, kVel));
      sum[next].attitude += nees3(et, f.P.block<3, 3>(kAtt, kAtt));
      ++next;
    }
    ASSERT_EQ(next, check_times.size());
  }
  // Average of kRuns 3-dof NEES values: kRuns * mean ~ chi2(3 kRuns).
  const double dof = 3.0 * kRuns;
  const double lo = chi2_quantile(dof, -1.959964) / kRuns;
  const double hi = chi2_quantile(dof, 1.959964) / kRuns;
  for (std::size_t i = 0; i < check_times.size(); ++i) {
    const Nees m{sum[i].position / kRuns, sum[i].velocity / kRuns, sum[i].attitude / kRuns};
    std::printf(
        "t = %.0f s: average NEES position %.3f velocity %.3f attitude %.3f (bounds %.3f..%.3f)\n",
        check_times[i], m.position, m.velocity, m.attitude, lo, hi);
    EXPECT_GT(m.position, lo);
    EXPECT_LT(m.position, hi);
    EXPECT_GT(m.velocity, lo);
    EXPECT_LT(m.velocity, hi);
    EXPECT_GT(m.attitude, lo);
    EXPECT_LT(m.attitude, hi);
  }
}

}  // namespace
}  // namespace legato
