// Jacobians of the generic chain against finite differences of forward kinematics (HyQ and a
// 6-leg x 6-joint test robot), and the leg gravity torque against the gradient of its potential.
#include <gtest/gtest.h>

#include <random>

#include "legato/estimator/kinematics.hpp"
#include "support/scenario.hpp"

namespace legato {
namespace {

LegJointVec random_q(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  LegJointVec q = LegJointVec::Zero();
  for (int j = 0; j < n; ++j) q[j] = u(rng);
  return q;
}

void check_jacobians(const RobotModel& model, int samples_per_leg) {
  std::mt19937_64 rng(42);
  constexpr double h = 1e-6;
  double worst = 0.0;
  for (int l = 0; l < model.num_legs; ++l) {
    const LegModel& leg = model.legs[static_cast<std::size_t>(l)];
    for (int s = 0; s < samples_per_leg; ++s) {
      const LegJointVec q = random_q(rng, leg.num_joints);
      LegKinematics k, kp, km;
      leg_forward_kinematics(leg, q, k);
      for (int j = 0; j < leg.num_joints; ++j) {
        LegJointVec qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        leg_forward_kinematics(leg, qp, kp);
        leg_forward_kinematics(leg, qm, km);
        const Vec3 fd = (kp.foot_position - km.foot_position) / (2 * h);
        worst = std::max(worst, (fd - k.foot_jacobian.col(j)).cwiseAbs().maxCoeff());
      }
      // Columns past the leg's joints stay zero.
      for (int j = leg.num_joints; j < kMaxJointsPerLeg; ++j) {
        EXPECT_EQ(k.foot_jacobian.col(j).norm(), 0.0);
      }
    }
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(Kinematics, HyqJacobianMatchesFiniteDifferences) { check_jacobians(test::hyq().robot, 50); }

TEST(Kinematics, HexapodSixJointJacobianMatchesFiniteDifferences) {
  const auto cfg =
      config::load_config(std::string(LEGATO_SOURCE_DIR "/config/examples/hexapod_6x6.yaml"));
  ASSERT_EQ(cfg.robot.num_legs, 6);
  for (int l = 0; l < 6; ++l) ASSERT_EQ(cfg.robot.legs[static_cast<std::size_t>(l)].num_joints, 6);
  check_jacobians(cfg.robot, 50);
}

TEST(Kinematics, HyqStandingPostureGeometry) {
  // Zero posture: the foot hangs 0.08 + 0.35 + 0.346 m below the HAA joint.
  const LegModel& lf = test::hyq().robot.legs[0];
  LegKinematics k;
  leg_forward_kinematics(lf, LegJointVec::Zero(), k);
  EXPECT_NEAR(k.foot_position.x(), 0.3735, 1e-12);
  EXPECT_NEAR(k.foot_position.y(), 0.207, 1e-12);
  EXPECT_NEAR(k.foot_position.z(), -(0.08 + 0.35 + 0.346), 1e-12);
  // HAA of +90 deg swings the leg to +y (axis x): foot at y = 0.207 + 0.776.
  LegJointVec q = LegJointVec::Zero();
  q[0] = M_PI / 2;
  leg_forward_kinematics(lf, q, k);
  EXPECT_NEAR(k.foot_position.y(), 0.207 + 0.776, 1e-12);
  EXPECT_NEAR(k.foot_position.z(), 0.0, 1e-12);
}

TEST(Kinematics, GravityTorqueIsGradientOfPotential) {
  // tau_g = dV/dq with V = -sum m_i g . com_i(q): check by finite differences of V.
  const LegModel& leg = test::hyq().robot.legs[2];
  const Vec3 g_b(0.3, -0.2, -9.7);
  std::mt19937_64 rng(7);
  auto potential = [&](const LegJointVec& q) {
    // Centre of mass of each link through the chain (same conventions as the model).
    Mat3 R = Mat3::Identity();
    Vec3 p = Vec3::Zero();
    double v = 0.0;
    for (int j = 0; j < leg.num_joints; ++j) {
      const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      p += R * jm.origin_xyz;
      R = R * jm.origin_rot * Eigen::AngleAxisd(q[j], jm.axis).toRotationMatrix();
      v -= jm.link_mass * g_b.dot(p + R * jm.link_com);
    }
    return v;
  };
  for (int s = 0; s < 20; ++s) {
    const LegJointVec q = random_q(rng, leg.num_joints);
    const LegJointVec tau = leg_gravity_torque(leg, q, g_b);
    for (int j = 0; j < leg.num_joints; ++j) {
      LegJointVec qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      EXPECT_NEAR(tau[j], (potential(qp) - potential(qm)) / 2e-6, 1e-6);
    }
  }
}

}  // namespace
}  // namespace legato
