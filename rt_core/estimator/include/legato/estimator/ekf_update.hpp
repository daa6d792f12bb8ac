#pragma once
// Kalman measurement updates of the error-state EKF: chi-squared gating, the Joseph form (valid
// for any gain, which the held-bias mode needs), injection into the nominal state and the
// attitude reset Jacobian.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <cstddef>

#include "legato/estimator/state.hpp"

namespace legato {

enum class UpdateOutcome { kApplied, kGated, kNotPositiveDefinite };

struct UpdateReport {
  UpdateOutcome outcome = UpdateOutcome::kApplied;
  double mahalanobis2 = 0.0;  // r^T S^-1 r
};

/// Injects an error-state estimate into the nominal state and applies the reset Jacobian
/// G = blockdiag(I, I, I - [dtheta/2]x, I, I, I) to the covariance, P <- G P G^T.
inline void inject_error(NominalState& x, Covariance& P, const ErrorVec& dx) {
  x.position += dx.segment<3>(kPos);
  x.velocity += dx.segment<3>(kVel);
  const Vec3 dtheta = dx.segment<3>(kAtt);
  x.orientation = (x.orientation * quat_exp(dtheta)).normalized();
  x.accel_bias += dx.segment<3>(kAccBias);
  x.gyro_bias += dx.segment<3>(kGyroBias);
  x.lo_bias += dx.segment<3>(kLoBias);
  const Mat3 G = Mat3::Identity() - 0.5 * skew(dtheta);
  P.middleRows<3>(kAtt) = (G * P.middleRows<3>(kAtt)).eval();
  P.middleCols<3>(kAtt) = (P.middleCols<3>(kAtt) * G.transpose()).eval();
  P.triangularView<Eigen::StrictlyLower>() = P.transpose();  // exactly symmetric again
}

/// Update from the cross covariance L = P H^T and the innovation covariance S = H P H^T + R of a
/// measurement, for a Jacobian H with few non-zero blocks (the callers form L and S from them at
/// O(18 * 18 * M)). `residual` is z - h(x).
/// With `hold_biases` the IMU-bias rows of K are zeroed (Schmidt "consider" states). With
/// `unobservable_axis` (a unit vector in the body frame) the attitude and gyro-bias rows of K lose
/// their component along it: the measurement carries no information about a rotation about that
/// axis, and letting it correct one through linearisation errors makes the filter inconsistent
/// (the yaw of a velocity-aided INS; cf. observability-constrained EKFs).
template <int M>
UpdateReport update_from_cross_covariance(NominalState& x, Covariance& P,
                                          const Eigen::Matrix<double, M, 1>& residual,
                                          const Eigen::Matrix<double, kStateDim, M>& L,
                                          const Eigen::Matrix<double, M, M>& S, double chi2_gate,
                                          bool hold_biases, bool force = false,
                                          const Vec3* unobservable_axis = nullptr) {
  using MatM = Eigen::Matrix<double, M, M>;
  using Gain = Eigen::Matrix<double, kStateDim, M>;
  UpdateReport rep;
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success) {
    rep.outcome = UpdateOutcome::kNotPositiveDefinite;
    return rep;
  }
  rep.mahalanobis2 = residual.dot(llt.solve(residual));
  if (!force && !(rep.mahalanobis2 <= chi2_gate)) {
    rep.outcome = UpdateOutcome::kGated;
    return rep;
  }
  // K = P H^T S^-1 = L S^-1   (S symmetric: K^T = S^-1 L^T).
  // S^-1 in closed form (3x3 cofactors; LU above that): cheaper than a blocked triangular solve
  // with 18 right-hand sides at these sizes. S is known positive definite from the LLT above.
  const MatM S_inv = S.inverse();
  Gain K = L * S_inv;
  if (hold_biases) K.template middleRows<6>(kAccBias).setZero();
  if (unobservable_axis) {
    const Mat3 project = Mat3::Identity() - (*unobservable_axis) * unobservable_axis->transpose();
    K.template middleRows<3>(kAtt) = (project * K.template middleRows<3>(kAtt)).eval();
    K.template middleRows<3>(kGyroBias) = (project * K.template middleRows<3>(kGyroBias)).eval();
  }
  // Joseph form P+ = (I - K H) P (I - K H)^T + K R K^T expanded with L = P H^T:
  //   P+ = P - K L^T - L K^T + K S K^T = P + K N^T - L K^T,   N = K S - L,
  // exact for any gain K (N = 0 for the optimal one; not for held biases). Only the upper triangle
  // is kept and mirrored, so P stays exactly symmetric.
  const Gain N = K * S - L;
  P.noalias() += K * N.transpose();
  P.noalias() -= L * K.transpose();
  P.template triangularView<Eigen::StrictlyLower>() = P.transpose();
  const ErrorVec dx = K * residual;
  inject_error(x, P, dx);
  return rep;
}

/// Update with a measurement whose Jacobian selects one contiguous block of the error state:
/// H = [0 .. I_M (at `offset`) .. 0], so L is a block of P's columns and S a diagonal block of P
/// plus R. The rest as update_from_cross_covariance.
template <int M>
UpdateReport update_selected_block(NominalState& x, Covariance& P,
                                   const Eigen::Matrix<double, M, 1>& residual,
                                   const Eigen::Matrix<double, M, M>& R, int offset,
                                   double chi2_gate, bool hold_biases, bool force = false,
                                   const Vec3* unobservable_axis = nullptr) {
  const Eigen::Matrix<double, M, M> S = P.template block<M, M>(offset, offset) + R;
  const Eigen::Matrix<double, kStateDim, M> L = P.template middleCols<M>(offset);
  return update_from_cross_covariance<M>(x, P, residual, L, S, chi2_gate, hold_biases, force,
                                         unobservable_axis);
}

/// One 3 x 3 block of a 3-row measurement Jacobian: H(:, offset .. offset + 2) = J.
struct JacobianBlock {
  int offset = 0;
  Mat3 J = Mat3::Identity();
};

/// Update with a 3-row measurement whose Jacobian is a few 3 x 3 blocks (the rest zero), such as
/// leg odometry's h = v + R^T b_lo: L = P H^T = sum_j P(:, o_j) J_j^T and S = sum_j J_j L(o_j, :)
/// + R are formed from those columns of P only. The rest as update_from_cross_covariance.
template <std::size_t N>
UpdateReport update_block_jacobian(NominalState& x, Covariance& P, const Vec3& residual,
                                   const std::array<JacobianBlock, N>& H, const Mat3& R,
                                   double chi2_gate, bool hold_biases, bool force = false,
                                   const Vec3* unobservable_axis = nullptr) {
  static_assert(N >= 1);
  Eigen::Matrix<double, kStateDim, 3> L =
      P.template middleCols<3>(H[0].offset) * H[0].J.transpose();
  for (std::size_t j = 1; j < N; ++j)
    L += P.template middleCols<3>(H[j].offset) * H[j].J.transpose();
  Mat3 S = H[0].J * L.template middleRows<3>(H[0].offset);
  for (std::size_t j = 1; j < N; ++j) S += H[j].J * L.template middleRows<3>(H[j].offset);
  S += R;
  return update_from_cross_covariance<3>(x, P, residual, L, Mat3(0.5 * (S + S.transpose())),
                                         chi2_gate, hold_biases, force, unobservable_axis);
}

/// Update with a general Jacobian H (M x 18); the same gating, Joseph form and reset.
template <int M>
UpdateReport update_dense(NominalState& x, Covariance& P,
                          const Eigen::Matrix<double, M, 1>& residual,
                          const Eigen::Matrix<double, M, kStateDim>& H,
                          const Eigen::Matrix<double, M, M>& R, double chi2_gate,
                          bool hold_biases) {
  using MatM = Eigen::Matrix<double, M, M>;
  using Gain = Eigen::Matrix<double, kStateDim, M>;
  UpdateReport rep;
  const Eigen::Matrix<double, kStateDim, M> PHt = P * H.transpose();
  const MatM S = H * PHt + R;
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success) {
    rep.outcome = UpdateOutcome::kNotPositiveDefinite;
    return rep;
  }
  rep.mahalanobis2 = residual.dot(llt.solve(residual));
  if (!(rep.mahalanobis2 <= chi2_gate)) {
    rep.outcome = UpdateOutcome::kGated;
    return rep;
  }
  Gain K = llt.solve(PHt.transpose()).transpose();
  if (hold_biases) K.template middleRows<6>(kAccBias).setZero();
  const Covariance IKH = Covariance::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P.template triangularView<Eigen::StrictlyLower>() = P.transpose();
  const ErrorVec dx = K * residual;
  inject_error(x, P, dx);
  return rep;
}

}  // namespace legato
