// Leg odometry's velocity bias b_lo (state.hpp): feet that settle into the floor make leg
// odometry's vertical velocity wrong for as long as the robot walks. AICP poses observe it: with
// b_lo's random walk the filter learns it and its height drifts less between two poses; without
// corrections b_lo is never driven and the filter is the one of paper eq. 1, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/corrections.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

constexpr double kRate = 1000.0;
constexpr std::size_t kSweepTicks = 3000;   // an AICP pose every 3 s (a 10 RPM half-turn)
constexpr std::size_t kLatencyTicks = 610;  // it arrives 0.61 s after its sweep (paper Table I)

std::vector<sim::SimSample> settling_trot(double seconds) {
  sim::SimulatorSpec s = test::hyq_walk(3.0, 0.4);
  s.imu = sim::mems_profile();
  s.joints = {1e-4, 5e-3, 0.5};
  s.errors.stance_settle = 0.003;  // m per stance: the rubber feet settling into a soft floor
  s.seed = 41;
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, s);
  std::vector<sim::SimSample> v;
  v.reserve(static_cast<std::size_t>(seconds * kRate));
  for (long k = 0; k < std::lround(seconds * kRate); ++k) v.push_back(simulator.step());
  return v;
}

struct Outcome {
  double height_rms = 0.0;   // m, IMU height against the truth after the first 15 s
  double height_mean = 0.0;  // m, the mean of that error
  Vec3 lo_bias = Vec3::Zero();
  double lo_bias_var_z = 0.0;
  std::vector<double> heights;  // every tick's estimated IMU height
};

/// Runs the trot; AICP poses from the truth up to `last_pose_tick` (none when 0).
Outcome run(const std::vector<sim::SimSample>& s, double lo_bias_random_walk,
            std::size_t last_pose_tick) {
  EstimatorParams p = test::hyq().estimator;
  p.imu.position_random_walk = 0.003;  // config/hyq.yaml's
  p.imu.lo_bias_random_walk_vertical = lo_bias_random_walk;
  p.imu.lo_bias_window_s = 10.0;
  Estimator est(test::hyq().robot, p);
  std::mt19937_64 rng(9);
  std::uint32_t seq = 0;
  Outcome o;
  double sum = 0.0, sum2 = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    est.tick(s[k].imu, s[k].joints);
    const std::size_t capture = k - kLatencyTicks;
    if (k > 6000 && capture <= last_pose_tick && capture % kSweepTicks == 0) {
      EXPECT_EQ(est.attach_correction(test::aicp_from_truth(s, capture, ++seq, rng)),
                AttachResult::kAttached);
    }
    const double z = est.posterior().x.position.z();
    o.heights.push_back(z);
    if (k >= 15000) {
      sum += z - s[k].truth.imu_position.z();
      sum2 += std::pow(z - s[k].truth.imu_position.z(), 2);
      ++n;
    }
  }
  o.height_rms = std::sqrt(sum2 / static_cast<double>(n));
  o.height_mean = sum / static_cast<double>(n);
  o.lo_bias = est.posterior().x.lo_bias;
  o.lo_bias_var_z = est.posterior().P(kLoBias + 2, kLoBias + 2);
  return o;
}

TEST(LegOdometryBias, AicpPosesTeachTheSettlingAndTheHeightDriftsLess) {
  const std::vector<sim::SimSample> s = settling_trot(40.0);
  const Outcome without = run(s, 0.0, s.size());
  const Outcome with = run(s, 0.002, s.size());
  std::printf(
      "height error after 15 s, RMS / mean: %.2f / %.2f mm without b_lo, %.2f / %.2f mm with; "
      "b_lo z %.2f mm/s\n",
      without.height_rms * 1e3, without.height_mean * 1e3, with.height_rms * 1e3,
      with.height_mean * 1e3, with.lo_bias.z() * 1e3);
  // The feet sink, so leg odometry sees the base rise less than it does: b_lo z > 0.
  EXPECT_GT(with.lo_bias.z(), 1e-3);
  EXPECT_LT(std::abs(with.lo_bias.x()) + std::abs(with.lo_bias.y()), 1e-12);  // not driven
  EXPECT_LT(with.height_rms, 0.6 * without.height_rms);
  EXPECT_LT(std::abs(with.height_mean), 0.5 * std::abs(without.height_mean));  // no lag behind
  EXPECT_EQ(without.lo_bias, Vec3::Zero());
}

TEST(LegOdometryBias, WithoutCorrectionsItIsNeverDrivenAndNothingChanges) {
  const std::vector<sim::SimSample> s = settling_trot(20.0);
  const Outcome off = run(s, 0.0, 0);
  const Outcome on = run(s, 0.002, 0);
  EXPECT_EQ(on.lo_bias, Vec3::Zero());
  EXPECT_EQ(on.lo_bias_var_z, 0.0);
  EXPECT_EQ(on.heights, off.heights);  // bit for bit
}

TEST(LegOdometryBias, ItsUncertaintyStopsGrowingWhenCorrectionsStop) {
  // The last pose is of 20 s (applied at 20.6 s). b_lo's random walk runs for 10 s more
  // (lo_bias_window_s): its variance grows from 22 to 30 s; from then on it only shrinks (leg
  // odometry's updates), from 31 s to the end.
  const std::vector<sim::SimSample> s = settling_trot(40.0);
  auto until = [&](std::size_t ticks) {
    return run(std::vector<sim::SimSample>(s.begin(), s.begin() + static_cast<long>(ticks)), 0.002,
               20000);
  };
  const Outcome at22 = until(22000), at31 = until(31000);
  const Outcome at40 = run(s, 0.002, 20000);
  std::printf("b_lo z sigma: %.2f mm/s at 22 s, %.2f at 31 s, %.2f at 40 s\n",
              std::sqrt(at22.lo_bias_var_z) * 1e3, std::sqrt(at31.lo_bias_var_z) * 1e3,
              std::sqrt(at40.lo_bias_var_z) * 1e3);
  EXPECT_GT(at31.lo_bias_var_z, 1.5 * at22.lo_bias_var_z);
  EXPECT_LE(at40.lo_bias_var_z, at31.lo_bias_var_z);
}

}  // namespace
}  // namespace legato
