#pragma once
// Inputs of one tick: one IMU sample and the joint sample assembled for it (drivers/ fills them;
// the simulator and replay do too).
#include <array>

#include "legato/estimator/types.hpp"

namespace legato {

struct ImuSample {
  TimeNs time_ns = 0;                  // sample time (CLOCK_MONOTONIC of the control computer)
  Vec3 angular_rate = Vec3::Zero();    // rad/s, IMU frame, raw (biases not removed)
  Vec3 specific_force = Vec3::Zero();  // m/s^2, IMU frame, raw (reads +g up when at rest)
};

struct LegJointSample {
  LegJointVec position = LegJointVec::Zero();  // raw encoder angle, rad
  LegJointVec velocity = LegJointVec::Zero();  // rad/s
  LegJointVec torque = LegJointVec::Zero();    // N m
  /// What a foot sensor measured, used as contact.force_source says (params.hpp): the normal
  /// force on the foot in N (foot_sensor: a force/torque sensor, pressure insoles), or 1 / 0 for
  /// a contact switch (contact_flag). Unused with the default, joint_torques.
  double foot_normal_force = 0.0;
  bool foot_contact_flag = false;
  /// False when any joint of the leg is stale or missing (drivers decide by age): the leg then
  /// takes no part in leg odometry for this tick.
  bool valid = true;
};

struct JointSample {
  TimeNs time_ns = 0;
  std::array<LegJointSample, kMaxLegs> legs{};
};

}  // namespace legato
