// Contact without contact sensors: ground reaction force from joint torques, the logistic and
// Schmitt-trigger models, impact detection.
#include <gtest/gtest.h>

#include "legato/estimator/contact_classifier.hpp"
#include "legato/estimator/kinematics.hpp"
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

}  // namespace
}  // namespace legato
