#pragma once
// A robot's `robot:` section from its URDF (liburdfdom): each leg is the chain of joints from the
// base link to a foot link. Fixed joints are folded into the next moving joint's origin (and
// their links' inertia into the moving link's), revolute and continuous joints become legato's
// joints, anything else in a leg is refused naming the joint. The IMU's mounting is the fixed
// transform from the base link to the IMU link; each foot's contact frame is the foot link's
// (a sphere's centre and radius when the link's collision is a sphere, a flat sole when it is a
// box or when asked). Start-up and tooling only: allocates and throws. docs/new_robot.md.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "legato/estimator/types.hpp"

namespace legato::urdf_import {

/// How a foot touches the ground.
enum class FootContact {
  kAuto,   // from the foot link's collision geometry: sphere -> point with its radius, box -> flat
  kPoint,  // a point (radius from a sphere collision when there is one, else 0)
  kFlat,   // a flat sole: the foot link's frame, its z axis the sole's normal
};

struct LegRequest {
  std::string name;       // legato's leg name (at most 15 characters), e.g. "LF" or "left"
  std::string foot_link;  // the URDF link whose frame is the foot's contact frame
  FootContact contact = FootContact::kAuto;
};

struct ImportRequest {
  std::string base_link;  // the floating base: the IMU and every leg are expressed in it
  std::string imu_link;   // empty: the IMU is at the base link's frame
  std::vector<LegRequest> legs;
};

struct ImportedJoint {
  std::string name;  // the URDF joint's name
  bool continuous = false;
  Vec3 origin_xyz = Vec3::Zero();  // in the previous moving joint's frame (the base for the first)
  Mat3 origin_rot = Mat3::Identity();
  Vec3 axis = Vec3::UnitX();  // unit, in this joint's frame
  /// The link the joint moves, with every link fixed to it (not past the next moving joint):
  /// their total mass and centre of mass in this joint's frame.
  double link_mass = 0.0;
  Vec3 link_com = Vec3::Zero();
};

struct ImportedFoot {
  std::string link;
  Vec3 xyz = Vec3::Zero();  // in the last joint's frame
  Mat3 rot = Mat3::Identity();
  double radius = 0.0;
  bool flat = false;
  std::string contact_from;  // what the contact frame was taken from, for the notes
};

struct ImportedLeg {
  std::string name;
  std::vector<ImportedJoint> joints;
  ImportedFoot foot;
};

struct ImportedRobot {
  std::string name;
  double total_mass = 0.0;  // every link's mass in the URDF
  std::string base_link;
  std::string imu_link;
  Vec3 imu_xyz = Vec3::Zero();  // the IMU in the base frame
  Mat3 imu_rot = Mat3::Identity();
  std::vector<ImportedLeg> legs;
  /// What the import assumed or left out, one line each (written as comments).
  std::vector<std::string> notes;
};

/// A URDF that cannot be turned into legs: what() names the link or joint and says why.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses `urdf_xml` (the text of a .urdf file; `source` names it in errors) and builds the legs
/// of `request`. Throws UrdfError.
ImportedRobot import_urdf(const std::string& urdf_xml, const ImportRequest& request,
                          std::string_view source);

/// The links of the URDF as an indented tree with each joint's type, for choosing the base, foot
/// and IMU links. Throws UrdfError.
std::string describe_urdf_tree(const std::string& urdf_xml, std::string_view source);

/// The robot as legato's YAML `robot:` section (config/hyq.yaml's schema), every number written
/// with the fewest digits that read back to the same double; rotations as rpy in radians.
std::string robot_section_yaml(const ImportedRobot& robot, std::string_view source);

/// Roll, pitch, yaw (URDF's R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix; at pitch
/// +-90 deg, where only yaw -+ roll is defined, roll is 0.
Vec3 matrix_to_rpy(const Mat3& R);

}  // namespace legato::urdf_import
