#pragma once
// Inverse kinematics of one leg from the same chain description the estimator uses: damped
// Newton steps on the foot position, seeded with the previous solution.
#include "legato/estimator/kinematics.hpp"

namespace legato::sim {

/// Solves leg_forward_kinematics(leg, q) = target (base frame) in place; returns the residual norm.
double solve_leg_ik(const LegModel& leg, const Vec3& target, LegJointVec& q,
                    int max_iterations = 30);

/// Least-squares joint rates for a foot velocity in the base frame: qdot = J^+ xdot.
LegJointVec joint_rates_for_foot_velocity(const LegModel& leg, const LegJointVec& q,
                                          const Vec3& foot_velocity);

/// Minimum-norm solution of J qdot = v for a 3 x n Jacobian.
LegJointVec min_norm_joint_rates(const LegJacobian& J, const Vec3& v, int num_joints);

}  // namespace legato::sim
