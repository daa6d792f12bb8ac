#pragma once
// Forward kinematics and Jacobians of one leg (a serial chain of revolute joints), in the base
// frame. Used by leg odometry (paper eq. 2) and by the contact classifier (f = -J^-T tau).
#include "legato/estimator/robot_model.hpp"

namespace legato {

struct LegKinematics {
  Vec3 foot_position = Vec3::Zero();                // x_b_f: foot centre in the base frame
  Mat3 foot_rotation = Mat3::Identity();            // R_b_f: the foot's contact frame in the base
  LegJacobian foot_jacobian = LegJacobian::Zero();  // d x_b_f / d q (columns past num_joints are 0)
  /// Joint axes in the base frame: the foot's angular velocity relative to the base is
  /// joint_axes * qdot (what makes a spherical foot roll).
  LegJacobian joint_axes = LegJacobian::Zero();
};

/// Foot position and its Jacobian for model joint angles q (first leg.num_joints entries used).
void leg_forward_kinematics(const LegModel& leg, const LegJointVec& q, LegKinematics& out);

/// Joint torques that hold the leg's own links against gravity, for the gravity vector g_b
/// expressed in the base frame (tau_g = -sum_i J_com_i^T m_i g_b).
LegJointVec leg_gravity_torque(const LegModel& leg, const LegJointVec& q, const Vec3& gravity_base);

/// Both of the above from one pass over the chain (what the tick uses).
void leg_kinematics_and_gravity_torque(const LegModel& leg, const LegJointVec& q,
                                       const Vec3& gravity_base, LegKinematics& out,
                                       LegJointVec& gravity_torque);

}  // namespace legato
