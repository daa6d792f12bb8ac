// legato's `robot:` section from an imported URDF, and the rpy angles it writes rotations as.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include "legato/urdf/urdf_import.hpp"

namespace legato::urdf_import {
namespace {

/// The fewest digits that read back to the same double; -0 is written 0.
std::string number(double x) {
  if (x == 0.0) return "0";
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return {buf.data(), result.ptr};
}

/// Appends every part to `out`.
void add(std::string& out, std::initializer_list<std::string_view> parts) {
  for (const std::string_view part : parts) out.append(part);
}

std::string vec(const Vec3& v) {
  std::string text;
  add(text, {"[", number(v.x()), ", ", number(v.y()), ", ", number(v.z()), "]"});
  return text;
}

/// A URDF name as a YAML scalar: as it is when it is made of letters, digits, '_', '-' and '.'
/// (and does not start with '-'), else double-quoted with '"' and '\\' escaped.
std::string yaml_name(const std::string& name) {
  const bool plain =
      !name.empty() && name[0] != '-' && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
      });
  if (plain) return name;
  std::string quoted = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

/// {xyz: [...], rpy: [...]}, the rpy left out when the rotation is the identity.
std::string pose(const Vec3& xyz, const Mat3& rot) {
  std::string text;
  add(text, {"{xyz: ", vec(xyz)});
  if (rot != Mat3::Identity()) add(text, {", rpy: ", vec(matrix_to_rpy(rot))});
  text += '}';
  return text;
}

}  // namespace

Vec3 matrix_to_rpy(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(0,0) = cos p cos y, R(1,0) = cos p sin y,
  // R(2,1) = cos p sin r, R(2,2) = cos p cos r.
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  // Below this, roll and yaw are each known only to ~1e-16 / cos_pitch (only yaw -+ roll is):
  // roll is set to 0 and yaw takes the whole rotation about z; the matrix that the angles give
  // back then differs from R by about cos_pitch, which is at most 1e-8 here.
  constexpr double kGimbalLock = 1e-8;
  if (cos_pitch < kGimbalLock) {
    // With roll 0: R(0,1) = -sin y, R(1,1) = cos y, whichever sign sin p has.
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

std::string robot_section_yaml(const ImportedRobot& robot, std::string_view source) {
  std::string y;
  add(y, {"# The robot: section of ", robot.name, ", written by legato-urdf from ", source, "\n"});
  add(y, {"# (base link ", robot.base_link, ", IMU link ", robot.imu_link, ").\n"});
  add(y,
      {"# Fixed joints are folded into the next moving joint's origin, their links' mass into\n"});
  add(y, {"# the moving link's. Rotations are rpy in radians, URDF's convention.\n"});
  for (const std::string& note : robot.notes) add(y, {"# - ", note, "\n"});
  add(y, {"robot:\n  name: ", yaml_name(robot.name), "\n"});
  add(y, {"  total_mass: ", number(robot.total_mass), "   # kg, every link of the URDF\n"});
  add(y, {"  imu: ", pose(robot.imu_xyz, robot.imu_rot), "   # ", robot.imu_link, "\n"});
  add(y, {"  legs:\n"});
  for (const ImportedLeg& leg : robot.legs) {
    add(y, {"    - name: ", yaml_name(leg.name), "\n      joints:\n"});
    for (const ImportedJoint& j : leg.joints) {
      add(y, {"        - name: ", yaml_name(j.name), j.continuous ? "   # continuous\n" : "\n"});
      add(y, {"          origin: ", pose(j.origin_xyz, j.origin_rot), "\n"});
      add(y, {"          axis: ", vec(j.axis), "\n"});
      if (j.link_mass > 0.0) {
        add(y, {"          link: {mass: ", number(j.link_mass), ", com: ", vec(j.link_com), "}\n"});
      }
    }
    add(y, {"      foot: {xyz: ", vec(leg.foot.xyz)});
    if (leg.foot.rot != Mat3::Identity()) add(y, {", rpy: ", vec(matrix_to_rpy(leg.foot.rot))});
    if (leg.foot.flat) {
      add(y, {", contact: flat"});
    } else {
      add(y, {", radius: ", number(leg.foot.radius)});
    }
    add(y, {"}   # ", leg.foot.link, "\n"});
  }
  return y;
}

}  // namespace legato::urdf_import
