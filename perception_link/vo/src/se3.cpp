#include "legato/vo/se3.hpp"

#include <cmath>

namespace legato::vo {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Mat6 adjoint(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  // T Exp(xi) T^-1 = Exp(Ad xi) with xi = [rho, phi]: rho' = R rho + t x (R phi), phi' = R phi.
  Mat6 a = Mat6::Zero();
  a.block<3, 3>(0, 0) = R;
  a.block<3, 3>(0, 3) = skew(t) * R;
  a.block<3, 3>(3, 3) = R;
  return a;
}

UncertainPose compose(const UncertainPose& a, const UncertainPose& b) {
  // a Exp(xa) b Exp(xb) = a b Exp(Ad(b^-1) xa) Exp(xb).
  UncertainPose r;
  r.R = a.R * b.R;
  r.t = a.R * b.t + a.t;
  const Eigen::Matrix3d Rbi = b.R.transpose();
  const Mat6 ad = adjoint(Rbi, -Rbi * b.t);
  r.cov = ad * a.cov * ad.transpose() + b.cov;
  return r;
}

UncertainPose inverse(const UncertainPose& a) {
  // (a Exp(x))^-1 = Exp(-x) a^-1 = a^-1 Exp(-Ad(a) x).
  UncertainPose r;
  r.R = a.R.transpose();
  r.t = -r.R * a.t;
  const Mat6 ad = adjoint(a.R, a.t);
  r.cov = ad * a.cov * ad.transpose();
  return r;
}

UncertainPose conjugate(const Eigen::Matrix3d& R_x, const Eigen::Vector3d& t_x,
                        const UncertainPose& a) {
  // X a Exp(xi) X^-1 = (X a X^-1) X Exp(xi) X^-1 = (X a X^-1) Exp(Ad(X) xi).
  UncertainPose r;
  r.R = R_x * a.R * R_x.transpose();
  r.t = R_x * a.t + t_x - r.R * t_x;
  const Mat6 ad = adjoint(R_x, t_x);
  r.cov = ad * a.cov * ad.transpose();
  return r;
}

}  // namespace legato::vo
