#pragma once
// The IMU's mounting on the base, levelled at start-up from the standing feet. A mount that is
// off by a degree in roll or pitch tilts the estimated base by as much: leg odometry's velocity,
// rotated into the world by that attitude, then climbs or sinks by tilt x speed, with the opposite
// sign after the robot turns round, and the first LIDAR map is built tilted. While the robot
// stands on level ground at initialisation the plane through its stance feet is level too: the
// rotation that takes that plane's normal (through the configured mounting, in the IMU frame)
// onto gravity's up (the mean specific force) is the mount's roll/pitch error. Yaw is unobservable
// standing still and is left as configured.
#include <array>

#include "legato/estimator/leg_odometry.hpp"
#include "legato/estimator/params.hpp"
#include "legato/estimator/types.hpp"

namespace legato {

enum class MountLevellingOutcome : int {
  kOff = 0,      // InitParams::level_mount_from_feet is false
  kApplied,      // the mounting was corrected by `correction`
  kTooFewFeet,   // fewer than three feet in contact, and no flat sole
  kFeetInALine,  // the stance feet do not span a plane (min_feet_spread_m)
  kTooLarge,     // the plane is tilted from gravity by more than max_mount_correction: ground
                 // not level, or the configured mounting is wrong by more than a residual
};

struct MountLevelling {
  MountLevellingOutcome outcome = MountLevellingOutcome::kOff;
  Mat3 correction = Mat3::Identity();  // IMU frame: R_imu_base(new) = correction R_imu_base(config)
  double angle_rad = 0.0;              // between the feet's plane normal and gravity's up
  int feet = 0;                        // in contact, used for the plane
};

/// The correction from the feet's contact points (IMU frame, through the configured mounting)
/// and the mean specific force at rest (IMU frame).
MountLevelling level_mount_from_feet(const std::array<FootObservation, kMaxLegs>& feet,
                                     int num_legs, const Vec3& mean_specific_force,
                                     const InitParams& params);

const char* mount_levelling_name(MountLevellingOutcome o);

}  // namespace legato
