#include "legato/estimator/correction_models.hpp"

#include <limits>

namespace legato {
namespace {

double seconds(TimeNs dt) { return static_cast<double>(dt) * kNsToS; }

}  // namespace

NominalState interpolate(const NominalState& x0, const NominalState& x1, double a) {
  NominalState x;
  x.position = x0.position + a * (x1.position - x0.position);
  x.velocity = x0.velocity + a * (x1.velocity - x0.velocity);
  x.orientation = x0.orientation.slerp(a, x1.orientation).normalized();
  x.accel_bias = x0.accel_bias + a * (x1.accel_bias - x0.accel_bias);
  x.gyro_bias = x0.gyro_bias + a * (x1.gyro_bias - x0.gyro_bias);
  x.lo_bias = x0.lo_bias + a * (x1.lo_bias - x0.lo_bias);
  return x;
}

UpdateReport apply_visual_odometry(FilterState& s, const Correction& c,
                                   const NominalState& at_start, const ImuMounting& m,
                                   const EstimatorParams& p) {
  // Base pose at t_start from the history (filter state is the IMU frame).
  const Mat3 R_wb_start = at_start.orientation.toRotationMatrix() * m.R_base_imu.transpose();
  const Vec3 p_wb_start = at_start.position - R_wb_start * m.t_base_imu;
  // Eq. 6: the base at t_end is the base at t_start moved by the measured relative translation.
  const Vec3 p_wb_end = p_wb_start + R_wb_start * c.translation;
  // As an IMU position at the entry's time.
  const Mat3 R_wi = s.x.orientation.toRotationMatrix();
  const Mat3 R_wb = R_wi * m.R_base_imu.transpose();
  const Vec3 v_w = R_wi * s.x.velocity;
  const Vec3 z = p_wb_end + R_wb * m.t_base_imu + v_w * seconds(s.time_ns - c.t_end_ns);
  const Mat3 R = R_wb_start * c.covariance.topLeftCorner<3, 3>() * R_wb_start.transpose();
  return update_selected_block<3>(s.x, s.P, Vec3(z - s.x.position), R, kPos, p.gating.chi2_3dof,
                                  p.bias_mode == BiasMode::kHold);
}

UpdateReport apply_aicp(FilterState& s, const Correction& c, const ImuMounting& m,
                        const EstimatorParams& p, bool ungated) {
  constexpr double kNoGate = std::numeric_limits<double>::infinity();
  const double dt = seconds(s.time_ns - c.t_end_ns);
  const Mat3 R_wb_m = c.rotation.normalized().toRotationMatrix();
  // Measured IMU pose, moved to the entry's time with the state's motion.
  const Mat3 R_wi = s.x.orientation.toRotationMatrix();
  const Vec3 p_wi_m = c.translation + R_wb_m * m.t_base_imu + (R_wi * s.x.velocity) * dt;
  const Mat3 R_wi_m = R_wb_m * m.R_base_imu * quat_exp(s.angular_velocity * dt).toRotationMatrix();
  // Covariance of (p_i, theta_i) from that of (p_b, theta_b): p_i = p_b + R_wb t_bi depends on
  // theta_b through -R_wb [t_bi]x, and theta_i = R_bi^T theta_b.
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.topRightCorner<3, 3>() = -R_wb_m * skew(m.t_base_imu);
  J.bottomRightCorner<3, 3>() = m.R_base_imu.transpose();
  const Eigen::Matrix<double, 6, 6> Ri = J * c.covariance * J.transpose();
  const bool hold = p.bias_mode == BiasMode::kHold;
  const Vec3 r_p = p_wi_m - s.x.position;

  if (p.corrections.aicp_fusion == AicpFusion::kPositionOrientation) {
    Eigen::Matrix<double, 6, 1> r;
    r.head<3>() = r_p;
    r.tail<3>() = quat_log(Quat(R_wi.transpose() * R_wi_m));
    Eigen::Matrix<double, 6, kStateDim> H = Eigen::Matrix<double, 6, kStateDim>::Zero();
    H.block<3, 3>(0, kPos).setIdentity();
    H.block<3, 3>(3, kAtt).setIdentity();
    return update_dense<6>(s.x, s.P, r, H, Ri, ungated ? kNoGate : p.gating.chi2_6dof, hold);
  }
  // Position + yaw: the world-z component of the rotation error R_m R^T; d(yaw)/d(dtheta) = e_z^T
  // R.
  Eigen::Matrix<double, 4, 1> r;
  r.head<3>() = r_p;
  r(3) = quat_log(Quat(R_wi_m * R_wi.transpose())).z();
  Eigen::Matrix<double, 4, kStateDim> H = Eigen::Matrix<double, 4, kStateDim>::Zero();
  H.block<3, 3>(0, kPos).setIdentity();
  H.block<1, 3>(3, kAtt) = R_wi.row(2);
  // Yaw variance: the world-z part of the rotation noise R_wi Sigma_theta_i R_wi^T.
  Eigen::Matrix<double, 4, 4> R4 = Eigen::Matrix<double, 4, 4>::Zero();
  R4.topLeftCorner<3, 3>() = Ri.topLeftCorner<3, 3>();
  const Eigen::Matrix<double, 1, 3> ez_R = R_wi.row(2);
  R4.block<3, 1>(0, 3) = Ri.topRightCorner<3, 3>() * ez_R.transpose();
  R4.block<1, 3>(3, 0) = R4.block<3, 1>(0, 3).transpose();
  R4(3, 3) = ez_R * Ri.bottomRightCorner<3, 3>() * ez_R.transpose();
  return update_dense<4>(s.x, s.P, r, H, R4, ungated ? kNoGate : p.gating.chi2_4dof, hold);
}

}  // namespace legato
