#include "legato/estimator/kinematics.hpp"

#include <array>

namespace legato {
namespace {

/// Joint frames of a chain in the base frame: origin and axis of each joint, plus rotations.
struct ChainFrames {
  std::array<Vec3, kMaxJointsPerLeg> origin;
  std::array<Vec3, kMaxJointsPerLeg> axis;
  std::array<Mat3, kMaxJointsPerLeg> rot;  // base <- joint frame, after the joint's rotation
};

void chain_frames(const LegModel& leg, const LegJointVec& q, ChainFrames& f) {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int j = 0; j < leg.num_joints; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const JointModel& jm = leg.joints[ju];
    p += R * jm.origin_xyz;
    R = R * jm.origin_rot;
    f.origin[ju] = p;
    f.axis[ju] = R * jm.axis;
    R = R * Eigen::AngleAxisd(q[j], jm.axis).toRotationMatrix();
    f.rot[ju] = R;
  }
}

}  // namespace

void leg_forward_kinematics(const LegModel& leg, const LegJointVec& q, LegKinematics& out) {
  ChainFrames f;
  chain_frames(leg, q, f);
  const int n = leg.num_joints;
  const auto last = static_cast<std::size_t>(n - 1);
  out.foot_position = f.origin[last] + f.rot[last] * leg.foot_xyz;
  out.foot_jacobian.setZero();
  // Revolute joint j moves the foot with velocity axis_j x (foot - origin_j) per unit rate.
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    out.foot_jacobian.col(j) = f.axis[ju].cross(out.foot_position - f.origin[ju]);
  }
}

LegJointVec leg_gravity_torque(const LegModel& leg, const LegJointVec& q, const Vec3& gravity_base) {
  ChainFrames f;
  chain_frames(leg, q, f);
  LegJointVec tau = LegJointVec::Zero();
  for (int i = 0; i < leg.num_joints; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const JointModel& link = leg.joints[iu];
    if (link.link_mass <= 0.0) continue;
    const Vec3 com = f.origin[iu] + f.rot[iu] * link.link_com;
    const Vec3 weight = link.link_mass * gravity_base;
    // Link i hangs from joints 0..i; holding it needs tau_j = -(axis_j x (com - o_j)) . weight.
    for (int j = 0; j <= i; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      tau[j] -= f.axis[ju].cross(com - f.origin[ju]).dot(weight);
    }
  }
  return tau;
}

}  // namespace legato
