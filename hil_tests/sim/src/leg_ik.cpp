#include "legato/sim/leg_ik.hpp"

#include <Eigen/Cholesky>

namespace legato::sim {
namespace {

/// Minimum-norm solution of J x = b for a 3 x n Jacobian (n <= 6): x = J^T (J J^T + l I)^-1 b.
LegJointVec min_norm_solve(const LegJacobian& J, const Vec3& b, int n, double damping) {
  const Mat3 JJt = J * J.transpose() + damping * Mat3::Identity();
  LegJointVec x = J.transpose() * JJt.ldlt().solve(b);
  x.tail(kMaxJointsPerLeg - n).setZero();
  return x;
}

}  // namespace

LegJointVec min_norm_joint_rates(const LegJacobian& J, const Vec3& v, int num_joints) {
  return min_norm_solve(J, v, num_joints, 0.0);
}

double solve_leg_ik(const LegModel& leg, const Vec3& target, LegJointVec& q, int max_iterations) {
  LegKinematics k;
  double err = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    leg_forward_kinematics(leg, q, k);
    const Vec3 e = target - k.foot_position;
    err = e.norm();
    if (err < 1e-13) break;
    q += min_norm_solve(k.foot_jacobian, e, leg.num_joints, 1e-12);
  }
  return err;
}

LegJointVec joint_rates_for_foot_velocity(const LegModel& leg, const LegJointVec& q,
                                          const Vec3& v) {
  LegKinematics k;
  leg_forward_kinematics(leg, q, k);
  return min_norm_solve(k.foot_jacobian, v, leg.num_joints, 0.0);
}

}  // namespace legato::sim
