#pragma once
// Rigid transforms with a 6 x 6 covariance of a right perturbation T = T_mean Exp(xi),
// xi = [rho (translation), phi (rotation vector)], and the first-order rules to chain and invert
// them (used to compound the VO window of paper eq. 6 and to carry it into the base frame, eq. 3).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace legato::vo {

using Mat6 = Eigen::Matrix<double, 6, 6>;

struct UncertainPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Mat6 cov = Mat6::Zero();
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v);
/// SO(3) exponential of a rotation vector.
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi);
/// Adjoint of (R, t) for right perturbations: Exp(Ad xi) T = T Exp(xi).
Mat6 adjoint(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

/// a * b; the two are taken as independent.
UncertainPose compose(const UncertainPose& a, const UncertainPose& b);
UncertainPose inverse(const UncertainPose& a);
/// X a X^-1 for an exactly known X (eq. 3: camera motion into base motion).
UncertainPose conjugate(const Eigen::Matrix3d& R_x, const Eigen::Vector3d& t_x,
                        const UncertainPose& a);

}  // namespace legato::vo
