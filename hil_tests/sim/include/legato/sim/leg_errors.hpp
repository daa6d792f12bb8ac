#pragma once
// Error sources of real legs and of the robot's calibration, each with a knob and a default of
// the size a HyQ-class robot shows (docs/simulator.md gives the reasons). All are on by default;
// LegErrors::none() turns them off.
#include <cstdint>

#include "legato/estimator/types.hpp"

namespace legato::sim {

struct LegErrors {
  /// Constant offset of each joint encoder (1 sigma): the residual of a jig calibration of
  /// absolute encoders, about 0.1 deg.
  double encoder_offset_sigma = 2e-3;  // rad
  /// Error of each link length and of the foot position (1 sigma): machining, assembly, foot
  /// pad wear.
  double link_length_sigma = 2e-3;  // m
  /// Compliance of the leg along the hip-foot line: aluminium links, hydraulic actuators and a
  /// rubber foot pad shorten a HyQ leg by about 2 mm at a trot's 425 N.
  double compliance = 5e-6;  // m/N
  /// Foot slips: a stance slides by up to slip_max (uniform, horizontal, random direction) over
  /// its first 30 % with this probability.
  double slip_probability = 0.25;
  double slip_max = 0.04;  // m
  /// Soft-terrain episodes (mats, gravel): a stance foot sinks by soft_sink over its stance.
  /// Episodes of soft_episode_s, a soft_fraction of them soft (evenly spread, seeded phase).
  double soft_sink = 0.004;  // m
  double soft_fraction = 0.25;
  double soft_episode_s = 8.0;
  /// Every stance foot also settles into the floor by stance_settle over its stance: the rubber
  /// foot pad creeps under the load and floor mats and joints give. Seen by the legs as the base
  /// rising: the Z drift of Table II.
  double stance_settle = 0.0012;  // m
  /// Residual of the IMU-to-kinematics (base frame) alignment: the true mounting differs from
  /// the config's by this roll, pitch, yaw. A machined mount and a gravity check leave about a
  /// degree: nobody calibrates it against the legs' kinematics on a hydraulic trunk.
  Vec3 imu_mount_rpy = Vec3(0.004, 0.015, 0.004);  // rad
  /// Leg dynamics the estimator's static force model ignores (tau = tau_g - J^T f): each
  /// joint's measured torque also carries the link inertia times the joint acceleration and
  /// viscous + Coulomb friction of the hydraulic actuator.
  double joint_inertia = 0.03;  // kg m^2, effective, per joint
  double joint_viscous = 0.5;   // N m s / rad
  double joint_coulomb = 1.0;   // N m (smoothed over 0.05 rad/s)

  static LegErrors none() {
    LegErrors e;
    e.encoder_offset_sigma = e.link_length_sigma = e.compliance = 0.0;
    e.slip_probability = e.soft_fraction = e.stance_settle = 0.0;
    e.imu_mount_rpy.setZero();
    e.joint_inertia = e.joint_viscous = e.joint_coulomb = 0.0;
    return e;
  }
};

/// Deterministic uniform number in [0, 1) from a seed and two indices (per stance, per episode).
double hash_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

}  // namespace legato::sim
