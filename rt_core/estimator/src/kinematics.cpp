#include "legato/estimator/kinematics.hpp"

#include <array>
#include <cmath>

namespace legato {
namespace {

/// Joint frames of a chain in the base frame: origin and axis of each joint, plus rotations.
struct ChainFrames {
  std::array<Vec3, kMaxJointsPerLeg> origin;
  std::array<Vec3, kMaxJointsPerLeg> axis;
  std::array<Mat3, kMaxJointsPerLeg> rot;  // base <- joint frame, after the joint's rotation
};

/// R <- R * Rot(axis, angle). Joints about a coordinate axis (all of HyQ's) take the short form:
/// two columns of R mix with cos and sin; any other axis goes through Rodrigues' formula.
void rotate_about_joint_axis(Mat3& R, const Vec3& axis, double angle) {
  int k = -1;
  if (axis.y() == 0.0 && axis.z() == 0.0)
    k = 0;
  else if (axis.x() == 0.0 && axis.z() == 0.0)
    k = 1;
  else if (axis.x() == 0.0 && axis.y() == 0.0)
    k = 2;
  if (k < 0) {
    R = (R * Eigen::AngleAxisd(angle, axis).toRotationMatrix()).eval();
    return;
  }
  const double c = std::cos(angle);
  const double s = axis[k] * std::sin(angle);  // axis[k] is +1 or -1
  const int a = (k + 1) % 3, b = (k + 2) % 3;  // Rot_k: e_a -> c e_a + s e_b, e_b -> -s e_a + c e_b
  const Vec3 ca = R.col(a), cb = R.col(b);
  R.col(a) = c * ca + s * cb;
  R.col(b) = c * cb - s * ca;
}

void chain_frames(const LegModel& leg, const LegJointVec& q, ChainFrames& f) {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int j = 0; j < leg.num_joints; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const JointModel& jm = leg.joints[ju];
    p += R * jm.origin_xyz;
    if (jm.origin_rot != Mat3::Identity()) R = (R * jm.origin_rot).eval();
    f.origin[ju] = p;
    f.axis[ju] = R * jm.axis;
    rotate_about_joint_axis(R, jm.axis, q[j]);
    f.rot[ju] = R;
  }
}

void foot_from_frames(const LegModel& leg, const ChainFrames& f, LegKinematics& out) {
  const int n = leg.num_joints;
  const auto last = static_cast<std::size_t>(n - 1);
  out.foot_position = f.origin[last] + f.rot[last] * leg.foot_xyz;
  out.foot_rotation = f.rot[last] * leg.foot_rot;
  out.foot_jacobian.setZero();
  out.joint_axes.setZero();
  // Revolute joint j moves the foot with velocity axis_j x (foot - origin_j) per unit rate.
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    out.foot_jacobian.col(j) = f.axis[ju].cross(out.foot_position - f.origin[ju]);
    out.joint_axes.col(j) = f.axis[ju];
  }
}

LegJointVec gravity_from_frames(const LegModel& leg, const ChainFrames& f,
                                const Vec3& gravity_base) {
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

}  // namespace

void leg_forward_kinematics(const LegModel& leg, const LegJointVec& q, LegKinematics& out) {
  ChainFrames f;
  chain_frames(leg, q, f);
  foot_from_frames(leg, f, out);
}

LegJointVec leg_gravity_torque(const LegModel& leg, const LegJointVec& q,
                               const Vec3& gravity_base) {
  ChainFrames f;
  chain_frames(leg, q, f);
  return gravity_from_frames(leg, f, gravity_base);
}

void leg_kinematics_and_gravity_torque(const LegModel& leg, const LegJointVec& q,
                                       const Vec3& gravity_base, LegKinematics& out,
                                       LegJointVec& gravity_torque) {
  ChainFrames f;
  chain_frames(leg, q, f);
  foot_from_frames(leg, f, out);
  gravity_torque = gravity_from_frames(leg, f, gravity_base);
}

}  // namespace legato
