// Contact without contact sensors: ground reaction force from joint torques, the logistic and
// Schmitt-trigger models, impact detection; and contact from what a robot measures instead
// (contact.force_source: a foot sensor's normal force, a contact switch).
#include <gtest/gtest.h>

#include <limits>

#include "legato/estimator/contact_classifier.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/estimator/kinematics.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

TEST(Contact, ForceFromTorquesRecoversTheGroundForce) {
  const LegModel& leg = test::hyq().robot.legs[0];
  LegJointVec q = test::hyq().nominal_q[0];
  q[0] = 0.1;
  LegKinematics k;
  leg_forward_kinematics(leg, q, k);
  const Vec3 g_b(0.5, 0.2, -9.78);
  const Vec3 f(20.0, -15.0, 410.0);  // ground pushes the foot up
  const LegJointVec tau_g = leg_gravity_torque(leg, q, g_b);
  const LegJointVec tau = tau_g - k.foot_jacobian.transpose() * f;
  const Vec3 f_est = ground_reaction_force(k.foot_jacobian, tau, tau_g, leg.num_joints);
  EXPECT_LT((f_est - f).norm(), 1e-4);  // N; the damping of the solve is 1e-9
  // Without compensating the leg's weight the estimate is off by tens of newtons.
  const Vec3 f_raw =
      ground_reaction_force(k.foot_jacobian, tau, LegJointVec::Zero(), leg.num_joints);
  EXPECT_GT((f_raw - f).norm(), 10.0);
}

TEST(Contact, LogisticProbability) {
  ContactParams p;  // beta0 -6, beta1 0.06: p = 0.5 at 100 N
  ContactClassifier c(p);
  EXPECT_NEAR(c.update(0, 100.0, 0.001).probability, 0.5, 1e-12);
  EXPECT_GT(c.update(0, 400.0, 0.001).probability, 0.9999);
  ContactClassifier c2(p);
  EXPECT_LT(c2.update(0, 0.0, 0.001).probability, 0.003);
}

TEST(Contact, SchmittTriggerHasHysteresis) {
  ContactParams p;
  p.model = ContactModel::kSchmittTrigger;
  p.impact_force_rate = 1e12;
  ContactClassifier c(p);
  EXPECT_EQ(c.update(1, 100.0, 0.001).probability, 0.0);  // between thresholds, starts open
  EXPECT_EQ(c.update(1, 150.0, 0.001).probability, 1.0);  // above high: closes
  EXPECT_EQ(c.update(1, 100.0, 0.001).probability, 1.0);  // between: stays closed
  EXPECT_EQ(c.update(1, 50.0, 0.001).probability, 0.0);   // below low: opens
  EXPECT_EQ(c.update(1, 100.0, 0.001).probability, 0.0);  // between: stays open
}

TEST(Contact, ImpactIsAFastForceRiseAndIsHeld) {
  ContactParams p;  // 40 kN/s, held 30 ms
  ContactClassifier c(p);
  EXPECT_FALSE(c.update(2, 0.0, 0.001).impact);
  EXPECT_FALSE(c.update(2, 30.0, 0.001).impact);  // 30 kN/s: a normal loading
  EXPECT_TRUE(c.update(2, 130.0, 0.001).impact);  // 100 kN/s
  for (int k = 0; k < 25; ++k) EXPECT_TRUE(c.update(2, 130.0, 0.001).impact) << k;
  for (int k = 0; k < 10; ++k) c.update(2, 130.0, 0.001);
  EXPECT_FALSE(c.update(2, 130.0, 0.001).impact);
  c.reset(2);
  EXPECT_FALSE(c.update(2, 600.0, 0.001).impact);  // no history after a reset: no rate
}

struct SourceRun {
  double stance_agreement = 0.0;  // share of foot-ticks whose contact matches the true stance
  double velocity_rms = 0.0;      // m/s, published base velocity
  std::uint64_t lo_updates = 0, non_finite = 0;
};

/// 10 s of HyQ trotting at 0.4 m/s with the contact force taken from `source`; the joint torques
/// are NaN unless the source is the torques (so nothing else can have read them), the foot sensor
/// reads 400 N in stance and 0 N in swing, the switch is the true stance.
SourceRun run_with_source(ContactForceSource source, bool nan_foot_force_at_5s = false) {
  EstimatorParams params = test::hyq().estimator;
  params.contact.force_source = source;
  Estimator est(test::hyq().robot, params);
  sim::RobotSimulator simulator(test::hyq().robot, test::hyq().nominal_q, test::hyq_walk(3, 0.4));
  SourceRun r;
  long agree = 0, feet = 0, n = 0;
  double sum_v2 = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const sim::SimSample& s = simulator.step();
    JointSample j = s.joints;
    for (int l = 0; l < 4; ++l) {
      LegJointSample& leg = j.legs[static_cast<std::size_t>(l)];
      const bool stance = s.truth.stance[static_cast<std::size_t>(l)];
      if (source != ContactForceSource::kJointTorques)
        leg.torque.setConstant(std::numeric_limits<double>::quiet_NaN());
      leg.foot_normal_force = stance ? 400.0 : 0.0;
      leg.foot_contact_flag = stance;
      if (nan_foot_force_at_5s && k == 5000 && l == 1)
        leg.foot_normal_force = std::numeric_limits<double>::quiet_NaN();
    }
    est.tick(s.imu, j);
    if (est.status() != EstimatorStatus::kRunning || k < 4000) continue;
    for (int l = 0; l < 4; ++l) {
      const FootObservation& f = est.feet()[static_cast<std::size_t>(l)];
      agree +=
          (f.valid && f.contact.probability >= 0.5) == s.truth.stance[static_cast<std::size_t>(l)];
      ++feet;
    }
    sum_v2 += (est.posterior_estimate().velocity - s.truth.velocity_base).squaredNorm();
    ++n;
  }
  r.stance_agreement = static_cast<double>(agree) / static_cast<double>(feet);
  r.velocity_rms = std::sqrt(sum_v2 / static_cast<double>(n));
  r.lo_updates = est.counters().lo_updates;
  r.non_finite = est.counters().legs_refused_non_finite;
  return r;
}

TEST(ContactSource, FootSensorAndSwitchTakeThePlaceOfTheTorques) {
  const SourceRun torques = run_with_source(ContactForceSource::kJointTorques);
  const SourceRun sensor = run_with_source(ContactForceSource::kFootSensor);
  const SourceRun flag = run_with_source(ContactForceSource::kContactFlag);
  std::printf(
      "stance agreement: torques %.4f, foot sensor %.4f, switch %.4f; velocity RMS "
      "%.4f / %.4f / %.4f m/s\n",
      torques.stance_agreement, sensor.stance_agreement, flag.stance_agreement,
      torques.velocity_rms, sensor.velocity_rms, flag.velocity_rms);
  // The sensor and the switch are the true stance: every foot-tick agrees (the torques' logistic
  // lags touchdown and lift-off by a few ticks).
  EXPECT_GT(sensor.stance_agreement, 0.999);
  EXPECT_DOUBLE_EQ(flag.stance_agreement, 1.0);
  EXPECT_GT(torques.stance_agreement, 0.9);
  // NaN torques were not read: leg odometry ran every tick, as with the torques.
  EXPECT_EQ(sensor.non_finite, 0u);
  EXPECT_EQ(flag.non_finite, 0u);
  EXPECT_GT(sensor.lo_updates, 6500u);
  EXPECT_GT(flag.lo_updates, 6500u);
  // And the base velocity is as good as with the torques (ideal legs: millimetres per second).
  EXPECT_LT(sensor.velocity_rms, 0.02);
  EXPECT_LT(flag.velocity_rms, 0.02);
  EXPECT_LT(torques.velocity_rms, 0.02);
}

TEST(ContactSource, ANonFiniteFootForceRefusesItsLegOnce) {
  const SourceRun r = run_with_source(ContactForceSource::kFootSensor, true);
  EXPECT_EQ(r.non_finite, 1u);
  EXPECT_GT(r.stance_agreement, 0.999);
}

}  // namespace
}  // namespace legato
