// Leg odometry (eq. 2): per-foot base velocity, probability weights, slip gate, adaptive sigma,
// refusals.
#include <gtest/gtest.h>

#include "legato/estimator/leg_odometry.hpp"

namespace legato {
namespace {

std::array<FootObservation, kMaxLegs> four_feet(const Vec3& base_velocity, const Vec3& w) {
  std::array<FootObservation, kMaxLegs> f{};
  const Vec3 pos[4] = {
      {0.37, 0.3, -0.6}, {0.37, -0.3, -0.6}, {-0.37, 0.3, -0.6}, {-0.37, -0.3, -0.6}};
  for (int l = 0; l < 4; ++l) {
    auto& o = f[static_cast<std::size_t>(l)];
    o.valid = true;
    o.position = pos[l];
    // A foot fixed in the world seen from a base moving with v and w: xdot = -v - w x x.
    o.velocity = -base_velocity - w.cross(o.position);
    o.contact.probability = 1.0;
  }
  return f;
}

TEST(LegOdometry, RecoversBaseVelocityFromFixedFeet) {
  LegOdometryParams p;
  LegOdometry lo(p);
  const Vec3 v(0.4, -0.1, 0.05), w(0.1, -0.2, 0.5);
  const auto m = lo.measure(four_feet(v, w), 4, w, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_LT((m.velocity - v).norm(), 1e-15);
  EXPECT_EQ(m.stance_legs, 4);
  EXPECT_NEAR(m.spread, 0.0, 1e-12);
}

TEST(LegOdometry, WeightsAreContactProbabilities) {
  LegOdometryParams p;
  p.slip_gate = 10.0;
  LegOdometry lo(p);
  const Vec3 v(0.4, 0.0, 0.0), w = Vec3::Zero();
  auto feet = four_feet(v, w);
  feet[0].velocity += Vec3(-0.3, 0, 0);  // this foot reads 0.3 m/s more
  feet[0].contact.probability = 0.5;
  const auto m = lo.measure(feet, 4, w, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.velocity.x(), 0.4 + 0.3 * 0.5 / 3.5, 1e-12);
}

TEST(LegOdometry, ARollingSoleDoesNotVote) {
  // A flat sole rolling on its toe (Estimator::mark_rolling_soles) is loaded but its frame's
  // origin moves: it must not pull the measurement, whatever its contact probability.
  LegOdometryParams p;
  p.slip_gate = 10.0;
  LegOdometry lo(p);
  const Vec3 v(0.3, 0.0, 0.0), w = Vec3::Zero();
  auto feet = four_feet(v, w);
  feet[1].velocity += Vec3(0.0, 0.0, -0.2);  // the origin of a sole rising on its toe
  feet[1].rolling = true;
  const auto m = lo.measure(feet, 4, w, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_FALSE(m.used[1]);
  EXPECT_EQ(m.stance_legs, 3);
  EXPECT_LT((m.velocity - v).norm(), 1e-15);
  feet[1].rolling = false;  // the same foot taken as flat moves the measurement by 0.05 m/s
  EXPECT_NEAR(lo.measure(feet, 4, w, 0.0).velocity.z(), 0.05, 1e-12);
}

TEST(LegOdometry, SlippingFootIsDroppedAndCounted) {
  LegOdometryParams p;  // slip gate 0.2 m/s
  LegOdometry lo(p);
  const Vec3 v(0.4, 0.0, 0.0), w = Vec3::Zero();
  auto feet = four_feet(v, w);
  feet[2].velocity += Vec3(0.5, 0.0, 0.0);  // foot sliding back at 0.5 m/s
  const auto m = lo.measure(feet, 4, w, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_TRUE(m.slipped[2]);
  EXPECT_FALSE(m.used[2]);
  EXPECT_EQ(m.stance_legs, 3);
  EXPECT_LT((m.velocity - v).norm(), 1e-15);
}

TEST(LegOdometry, TwoStanceFeetAndPreviousMeasurementOutvoteASlip) {
  // Trot: two feet in stance; one slips. The previous measurement breaks the tie.
  LegOdometryParams p;
  LegOdometry lo(p);
  const Vec3 v(0.4, 0.0, 0.0), w = Vec3::Zero();
  auto feet = four_feet(v, w);
  ASSERT_TRUE(lo.measure(feet, 4, w, 0.0).valid);  // a clean tick first
  feet[1].valid = false;
  feet[2].valid = false;
  feet[3].velocity += Vec3(0.0, -0.4, 0.0);
  const auto m = lo.measure(feet, 4, w, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_TRUE(m.slipped[3]);
  EXPECT_LT((m.velocity - v).norm(), 1e-15);
}

TEST(LegOdometry, AdaptiveSigmaGrowsWithImpactsAndRelaxes) {
  LegOdometryParams p;
  LegOdometry lo(p);
  const Vec3 v = Vec3::Zero(), w = Vec3::Zero();
  auto feet = four_feet(v, w);
  EXPECT_NEAR(lo.measure(feet, 4, w, 0.0).sigma, p.sigma0, 1e-15);
  feet[0].contact.impact = true;
  double s = 0.0;
  for (int k = 0; k < 300; ++k) s = lo.measure(feet, 4, w, 0.0).sigma;
  // Converges to beta sigma0 + (1 - beta)(sigma0 + impact_sigma).
  EXPECT_NEAR(s, p.sigma0 + (1 - p.beta) * p.impact_sigma, 1e-6);
  feet[0].contact.impact = false;
  for (int k = 0; k < 200; ++k) s = lo.measure(feet, 4, w, 0.0).sigma;
  EXPECT_NEAR(s, p.sigma0, 1e-8);
}

TEST(LegOdometry, RefusesTooFewLegsAndTooFast) {
  LegOdometryParams p;
  p.min_stance_legs = 2;
  LegOdometry lo(p);
  const Vec3 w = Vec3::Zero();
  auto feet = four_feet(Vec3::Zero(), w);
  for (int l = 1; l < 4; ++l) feet[static_cast<std::size_t>(l)].contact.probability = 0.1;
  EXPECT_EQ(lo.measure(feet, 4, w, 0.0).refusal, LegOdometryRefusal::kTooFewStanceLegs);
  const Vec3 fast(5.0, 0, 0);
  EXPECT_EQ(lo.measure(four_feet(fast, w), 4, w, 0.0).refusal, LegOdometryRefusal::kTooFast);
}

TEST(LegOdometry, KinematicCovarianceCombinesFeet) {
  // Four equal feet with the same covariance C: the mean has C / 4 (plus sigma^2 I).
  LegOdometryParams p;
  LegOdometry lo(p);
  auto feet = four_feet(Vec3::Zero(), Vec3::Zero());
  for (auto& f : feet) f.velocity_covariance = Mat3::Identity() * 4e-4;
  const auto m = lo.measure(feet, 4, Vec3::Zero(), 0.0);
  EXPECT_NEAR(m.covariance(0, 0), 1e-4 + p.sigma0 * p.sigma0, 1e-15);
}

}  // namespace
}  // namespace legato
