// Measurement updates: the selection-structured Joseph update equals the dense one, gating refuses
// outliers without touching the state, held biases are not changed, and the reset Jacobian keeps
// the covariance consistent with the injected attitude.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "legato/estimator/ekf_update.hpp"

namespace legato {
namespace {

Covariance random_spd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Covariance A;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) A(i, j) = n(rng);
  return A * A.transpose() * 1e-3 + Covariance::Identity() * 1e-4;
}

/// A structured update (a) and the dense Joseph one (b) of the same measurement from the same
/// state: both applied, the same distance, covariance and state.
void expect_same_update(const UpdateReport& a, const UpdateReport& b, const NominalState& x1,
                        const NominalState& x2, const Covariance& P1, const Covariance& P2) {
  ASSERT_EQ(a.outcome, UpdateOutcome::kApplied);
  ASSERT_EQ(b.outcome, UpdateOutcome::kApplied);
  EXPECT_NEAR(a.mahalanobis2, b.mahalanobis2, 1e-9);
  EXPECT_LT((P1 - P2).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((x1.position - x2.position).norm(), 1e-15);
  EXPECT_LT((x1.velocity - x2.velocity).norm(), 1e-15);
  EXPECT_LT(quat_log(x1.orientation.conjugate() * x2.orientation).norm(), 1e-15);
  EXPECT_LT((x1.lo_bias - x2.lo_bias).norm(), 1e-15);
}

TEST(EkfUpdate, SelectedBlockEqualsDenseJoseph) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int offset : {int(kPos), int(kVel), int(kAtt), int(kLoBias)}) {
    for (bool hold : {false, true}) {
      NominalState x1;
      x1.orientation = quat_exp(Vec3(0.1, -0.2, 0.3));
      NominalState x2 = x1;
      Covariance P1 = random_spd(rng), P2 = P1;
      const Vec3 r(0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng));
      const Mat3 R = Mat3::Identity() * 1e-3;
      Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
      H.block<3, 3>(0, offset).setIdentity();
      const auto a = update_selected_block<3>(x1, P1, r, R, offset, 1e9, hold);
      const auto b = update_dense<3>(x2, P2, r, H, R, 1e9, hold);
      expect_same_update(a, b, x1, x2, P1, P2);
      if (hold) {
        EXPECT_EQ(x1.accel_bias, Vec3::Zero());
        EXPECT_EQ(x1.gyro_bias, Vec3::Zero());
      }
      // The Joseph form keeps P positive definite.
      Eigen::SelfAdjointEigenSolver<Covariance> es(P1);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    }
  }
}

// Leg odometry's model h = v + R^T b_lo (Estimator::apply_leg_odometry): H has blocks at the
// velocity, the attitude and the bias. The update from those blocks equals the dense Joseph
// update, and moves the bias.
TEST(EkfUpdate, BlockJacobianUpdateEqualsDenseJoseph) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (bool hold : {false, true}) {
    NominalState x1;
    x1.orientation = quat_exp(Vec3(0.1, -0.2, 0.3));
    x1.lo_bias = Vec3(0.0, 0.0, 0.004);
    NominalState x2 = x1;
    Covariance P1 = random_spd(rng), P2 = P1;
    const Vec3 r(0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng));
    const Mat3 R = Mat3::Identity() * 1e-3;
    const Mat3 Rt = x1.orientation.toRotationMatrix().transpose();
    const std::array<JacobianBlock, 3> blocks = {JacobianBlock{kVel, Mat3::Identity()},
                                                 JacobianBlock{kAtt, skew(Rt * x1.lo_bias)},
                                                 JacobianBlock{kLoBias, Rt}};
    Eigen::Matrix<double, 3, kStateDim> H = Eigen::Matrix<double, 3, kStateDim>::Zero();
    for (const JacobianBlock& b : blocks) H.block<3, 3>(0, b.offset) = b.J;
    const auto a = update_block_jacobian<3>(x1, P1, r, blocks, R, 1e9, hold);
    const auto b = update_dense<3>(x2, P2, r, H, R, 1e9, hold);
    expect_same_update(a, b, x1, x2, P1, P2);
    EXPECT_GT((x1.lo_bias - Vec3(0.0, 0.0, 0.004)).norm(), 1e-4);  // the update corrects b_lo
    if (hold) {
      EXPECT_EQ(x1.accel_bias, Vec3::Zero());  // held IMU biases only
    }
  }
}

TEST(EkfUpdate, GatedMeasurementLeavesStateUntouched) {
  NominalState x;
  x.velocity = Vec3(0.3, 0.0, 0.0);
  Covariance P = Covariance::Identity() * 1e-4;
  const NominalState x0 = x;
  const Covariance P0 = P;
  const Vec3 r(1.0, 0.0, 0.0);  // 1 m/s off with sigma ~ 1.4 cm/s: d^2 ~ 5000
  const auto rep = update_selected_block<3>(x, P, r, Mat3::Identity() * 1e-4, kVel, 16.27, false);
  EXPECT_EQ(rep.outcome, UpdateOutcome::kGated);
  EXPECT_NEAR(rep.mahalanobis2, 1.0 / 2e-4, 1e-6);
  EXPECT_EQ(x.velocity, x0.velocity);
  EXPECT_EQ(P, P0);
  // Forced, the same residual is applied.
  const auto forced =
      update_selected_block<3>(x, P, r, Mat3::Identity() * 1e-4, kVel, 16.27, false, true);
  EXPECT_EQ(forced.outcome, UpdateOutcome::kApplied);
  EXPECT_NEAR(x.velocity.x(), 0.3 + 0.5, 1e-12);
}

TEST(EkfUpdate, NotPositiveDefiniteInnovationIsRefused) {
  NominalState x;
  Covariance P = Covariance::Zero();
  const NominalState x0 = x;
  const auto rep = update_selected_block<3>(x, P, Vec3(1, 0, 0), Mat3::Zero(), kVel, 16.27, false);
  EXPECT_EQ(rep.outcome, UpdateOutcome::kNotPositiveDefinite);
  EXPECT_EQ(x.velocity, x0.velocity);
}

TEST(EkfUpdate, ResetJacobianRotatesAttitudeCovariance) {
  // G = I - [dtheta/2]x on the attitude block.
  NominalState x;
  Covariance P = Covariance::Identity();
  ErrorVec dx = ErrorVec::Zero();
  dx.segment<3>(kAtt) = Vec3(0.0, 0.0, 0.2);
  inject_error(x, P, dx);
  const Mat3 G = Mat3::Identity() - 0.5 * skew(Vec3(0, 0, 0.2));
  EXPECT_LT((P.block<3, 3>(kAtt, kAtt) - G * G.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(quat_log(x.orientation).z(), 0.2, 1e-15);
}

}  // namespace
}  // namespace legato
