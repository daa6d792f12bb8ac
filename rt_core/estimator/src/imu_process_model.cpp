#include "legato/estimator/imu_process_model.hpp"

namespace legato {
namespace {

/// Non-identity 3x3 blocks of Phi (block rows/columns: p, v, theta, b_a, b_w, b_lo):
///   Phi = [ I  Fpv  Fpt   0    0    0 ]
///         [ 0  Fvv  Fvt  -dtI  Fvg  0 ]
///         [ 0   0   Ftt   0  -dtI   0 ]
///         [ 0   0    0    I    0    0 ]
///         [ 0   0    0    0    I    0 ]
///         [ 0   0    0    0    0    I ]   (b_lo: a random walk, unrelated to the IMU's motion)
struct TransitionBlocks {
  Mat3 Fpv, Fpt, Fvv, Fvt, Fvg, Ftt;
  double dt;
};

TransitionBlocks transition_blocks(const NominalState& x, const ImuStepInput& u, const Vec3& g_w) {
  const Mat3 R = x.orientation.toRotationMatrix();
  const double dt = u.dt;
  TransitionBlocks b;
  b.dt = dt;
  b.Fpv = R * dt;                                             // d p_dot / d dv     = R
  b.Fpt = -R * skew(x.velocity) * dt;                         // d p_dot / d dtheta = -R [v]x
  b.Fvv = Mat3::Identity() - skew(u.angular_rate) * dt;       // -[w]x
  b.Fvt = skew(R.transpose() * g_w) * dt;                     // d (R^T g) / d dtheta = [R^T g]x
  b.Fvg = -skew(x.velocity) * dt;                             // d (-w x v) / d db_w = -[v]x
  b.Ftt = quat_exp(-u.angular_rate * dt).toRotationMatrix();  // Exp(-w dt)
  return b;
}

/// Half of the discrete process noise, diagonal: (dt/2) * G Qc G^T.
Eigen::Matrix<double, kStateDim, 1> half_process_noise(double dt, const ImuNoiseParams& n,
                                                       bool estimate_biases, bool drive_lo_bias) {
  Eigen::Matrix<double, kStateDim, 1> q = Eigen::Matrix<double, kStateDim, 1>::Zero();
  const double h = 0.5 * dt;
  q.segment<3>(kPos).setConstant(h * n.position_random_walk * n.position_random_walk);
  q.segment<3>(kVel).setConstant(h * n.accel_noise_density * n.accel_noise_density);
  q.segment<3>(kAtt).setConstant(h * n.gyro_noise_density * n.gyro_noise_density);
  if (estimate_biases) {
    q.segment<3>(kAccBias).setConstant(h * n.accel_bias_random_walk * n.accel_bias_random_walk);
    q.segment<3>(kGyroBias).setConstant(h * n.gyro_bias_random_walk * n.gyro_bias_random_walk);
  }
  if (drive_lo_bias) {
    const double lo_h = n.lo_bias_random_walk_horizontal, lo_v = n.lo_bias_random_walk_vertical;
    q.segment<3>(kLoBias) << h * lo_h * lo_h, h * lo_h * lo_h, h * lo_v * lo_v;
  }
  return q;
}

}  // namespace

void propagate_nominal(NominalState& x, const ImuStepInput& u, const Vec3& g_w) {
  const double dt = u.dt;
  const Quat dq = quat_exp(u.angular_rate * dt);
  const Quat q_mid = (x.orientation * quat_exp(u.angular_rate * (0.5 * dt))).normalized();
  const Vec3 acc_w = q_mid * u.specific_force + g_w;
  const Vec3 v_w = x.orientation * x.velocity;
  x.position += v_w * dt + 0.5 * dt * dt * acc_w;
  x.orientation = (x.orientation * dq).normalized();
  x.velocity = x.orientation.conjugate() * (v_w + acc_w * dt);
}

void propagate_covariance(Covariance& P, const NominalState& x, const ImuStepInput& u,
                          const Vec3& g_w, const ImuNoiseParams& noise, bool estimate_biases,
                          bool drive_lo_bias) {
  const TransitionBlocks b = transition_blocks(x, u, g_w);
  const auto qh = half_process_noise(u.dt, noise, estimate_biases, drive_lo_bias);
  Covariance Pp = P;
  Pp.diagonal() += qh;
  const double dt = b.dt;

  // M = Phi * Pp, by block rows.
  Covariance M;
  M.middleRows<3>(kPos) =
      Pp.middleRows<3>(kPos) + b.Fpv * Pp.middleRows<3>(kVel) + b.Fpt * Pp.middleRows<3>(kAtt);
  M.middleRows<3>(kVel) = b.Fvv * Pp.middleRows<3>(kVel) + b.Fvt * Pp.middleRows<3>(kAtt) -
                          dt * Pp.middleRows<3>(kAccBias) + b.Fvg * Pp.middleRows<3>(kGyroBias);
  M.middleRows<3>(kAtt) = b.Ftt * Pp.middleRows<3>(kAtt) - dt * Pp.middleRows<3>(kGyroBias);
  M.middleRows<9>(kAccBias) = Pp.middleRows<9>(kAccBias);

  // P = M * Phi^T. P is symmetric, so only the block-upper triangle (block row i <= block
  // column j) is computed; the lower triangle is mirrored below.
  auto Mb = [&M](int i, int k) { return M.block<3, 3>(i, k); };
  for (int i = kPos; i <= kLoBias; i += 3) {
    if (i <= kPos)
      P.block<3, 3>(i, kPos) =
          Mb(i, kPos) + Mb(i, kVel) * b.Fpv.transpose() + Mb(i, kAtt) * b.Fpt.transpose();
    if (i <= kVel)
      P.block<3, 3>(i, kVel) = Mb(i, kVel) * b.Fvv.transpose() + Mb(i, kAtt) * b.Fvt.transpose() -
                               dt * Mb(i, kAccBias) + Mb(i, kGyroBias) * b.Fvg.transpose();
    if (i <= kAtt) P.block<3, 3>(i, kAtt) = Mb(i, kAtt) * b.Ftt.transpose() - dt * Mb(i, kGyroBias);
    if (i <= kAccBias) P.block<3, 3>(i, kAccBias) = Mb(i, kAccBias);
    if (i <= kGyroBias) P.block<3, 3>(i, kGyroBias) = Mb(i, kGyroBias);
    P.block<3, 3>(i, kLoBias) = Mb(i, kLoBias);
  }
  P.diagonal() += qh;
  // Keep P exactly symmetric (round-off would otherwise accumulate over millions of ticks).
  P.triangularView<Eigen::StrictlyLower>() = P.transpose();
}

Covariance error_transition(const NominalState& x, const ImuStepInput& u, const Vec3& g_w) {
  const TransitionBlocks b = transition_blocks(x, u, g_w);
  Covariance F = Covariance::Identity();
  F.block<3, 3>(kPos, kVel) = b.Fpv;
  F.block<3, 3>(kPos, kAtt) = b.Fpt;
  F.block<3, 3>(kVel, kVel) = b.Fvv;
  F.block<3, 3>(kVel, kAtt) = b.Fvt;
  F.block<3, 3>(kVel, kAccBias) = -b.dt * Mat3::Identity();
  F.block<3, 3>(kVel, kGyroBias) = b.Fvg;
  F.block<3, 3>(kAtt, kAtt) = b.Ftt;
  F.block<3, 3>(kAtt, kGyroBias) = -b.dt * Mat3::Identity();
  return F;
}

void propagate_covariance_dense(Covariance& P, const NominalState& x, const ImuStepInput& u,
                                const Vec3& g_w, const ImuNoiseParams& noise, bool estimate_biases,
                                bool drive_lo_bias) {
  const Covariance F = error_transition(x, u, g_w);
  const Covariance Qh =
      half_process_noise(u.dt, noise, estimate_biases, drive_lo_bias).asDiagonal();
  P = F * (P + Qh) * F.transpose() + Qh;
}

}  // namespace legato
