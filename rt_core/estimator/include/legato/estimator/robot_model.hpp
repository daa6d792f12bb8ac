#pragma once
// Generic kinematic description of a legged robot: each leg is a serial chain of revolute joints
// with an origin (xyz, rpy) and an axis, as URDF joints are. Filled by the config library
// (config/loader) from YAML; immutable after start-up (Pinocchio's model/workspace split).
#include <array>
#include <string_view>

#include "legato/estimator/types.hpp"

namespace legato {

struct JointModel {
  /// Pose of this joint's frame in the parent frame (the base for the first joint of a leg,
  /// the previous joint's frame otherwise) at zero joint angle.
  Vec3 origin_xyz = Vec3::Zero();
  Mat3 origin_rot = Mat3::Identity();
  /// Unit rotation axis in this joint's frame.
  Vec3 axis = Vec3::UnitX();
  /// Model angle = sign * (raw encoder angle) + offset; likewise for velocity (sign only) and
  /// torque (sign only). Lets the config absorb each drive's mounting.
  double sign = 1.0;
  double offset = 0.0;
  /// Mass and centre of mass (in this joint's frame) of the link the joint moves; used to remove
  /// the leg's own weight from the ground reaction force.
  double link_mass = 0.0;
  Vec3 link_com = Vec3::Zero();
};

struct LegModel {
  std::array<char, 16> name{};  // NUL-terminated, e.g. "LF"
  int num_joints = 0;
  std::array<JointModel, kMaxJointsPerLeg> joints{};
  /// Foot centre in the last joint's frame.
  Vec3 foot_xyz = Vec3::Zero();
  double foot_radius = 0.0;
  /// Orientation of the foot's contact frame in the last joint's frame. For a flat sole, its
  /// z axis is the sole's normal (out of the ground when flat on it).
  Mat3 foot_rot = Mat3::Identity();
  /// A flat sole (a humanoid's foot) rather than a point or a sphere: while it is flat on the
  /// ground its orientation is held too, not only its position (docs/architecture.md).
  bool flat_foot = false;

  [[nodiscard]] std::string_view name_view() const { return {name.data()}; }
};

struct RobotModel {
  int num_legs = 0;
  std::array<LegModel, kMaxLegs> legs{};
  double total_mass = 0.0;
  /// Pose of the IMU in the base frame (p_b = R_base_imu * p_imu + t_base_imu).
  Mat3 R_base_imu = Mat3::Identity();
  Vec3 t_base_imu = Vec3::Zero();

  [[nodiscard]] int num_joints() const {
    int n = 0;
    for (int l = 0; l < num_legs; ++l) n += legs[static_cast<std::size_t>(l)].num_joints;
    return n;
  }
};

}  // namespace legato
