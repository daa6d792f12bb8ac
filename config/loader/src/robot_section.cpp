#include "robot_section.hpp"

#include <cstddef>
#include <string>
#include <vector>

#include "units.hpp"

namespace legato::config::detail {
namespace {

constexpr double kMinAxisNorm = 1e-9;
/// LegModel::name holds this many characters plus the terminating NUL.
constexpr std::size_t kMaxLegNameLength = sizeof(LegModel::name) - 1;

/// A name: non-empty text.
std::string read_name(const Value& v) {
  std::string name = v.string();
  if (name.empty()) v.fail("must not be empty");
  return name;
}

/// The orientation of a pose: rpy_deg: [r, p, y] in degrees, or rpy: [r, p, y] in radians (as
/// URDF writes it, and legato-urdf), never both; zero when neither is given.
Mat3 read_rotation(const MapReader& pose) {
  const auto rpy_deg = pose.find("rpy_deg");
  const auto rpy = pose.find("rpy");
  if (rpy_deg && rpy) rpy->fail("give rpy (radians) or rpy_deg (degrees), not both");
  Vec3 r = Vec3::Zero();
  if (rpy_deg) r = rpy_deg->vec3().unaryExpr([](double d) { return deg_to_rad(d); });
  if (rpy) r = rpy->vec3();
  return rpy_to_matrix(r.x(), r.y(), r.z());
}

/// {xyz: [x, y, z], rpy_deg: [r, p, y] | rpy: [r, p, y]} with the orientation optional (zero).
void read_pose(const Value& v, Vec3& xyz, Mat3& rot) {
  const MapReader pose = v.map({"xyz", "rpy_deg", "rpy"});
  xyz = pose.get("xyz").vec3();
  rot = read_rotation(pose);
}

/// Names already used in one scope (the legs of the robot, the joints of a leg).
struct SeenName {
  std::string name;
  std::string path;
  int line;
};

/// Reads a name that must differ from every name in `seen`, and records it there.
std::string read_unique_name(const Value& v, std::vector<SeenName>& seen, const char* what) {
  std::string name = read_name(v);
  for (const SeenName& other : seen) {
    if (other.name == name) {
      v.fail(std::string("duplicate ") + what + " name '" + name + "' (first used by " +
             other.path + " at line " + std::to_string(other.line) + ")");
    }
  }
  seen.push_back({name, v.path(), v.line()});
  return name;
}

std::string format_vec3(const Vec3& v) {
  std::string text = "[";
  text += format_number(v.x());
  text += ", ";
  text += format_number(v.y());
  text += ", ";
  text += format_number(v.z());
  text += ']';
  return text;
}

void read_joint(const Value& v, JointModel& joint, std::string& name,
                std::vector<SeenName>& seen_names) {
  const MapReader j = v.map({"name", "origin", "axis", "sign", "offset_deg", "link"});
  name = read_unique_name(j.get("name"), seen_names, "joint");
  read_pose(j.get("origin"), joint.origin_xyz, joint.origin_rot);

  const Value axis_value = j.get("axis");
  const Vec3 axis = axis_value.vec3();
  if (!(axis.norm() > kMinAxisNorm)) {
    axis_value.fail("must have non-zero length (got " + format_vec3(axis) + ")");
  }
  joint.axis = axis.normalized();

  joint.sign = 1.0;
  if (auto sign = j.find("sign")) {
    joint.sign = sign->number();
    if (joint.sign != 1.0 && joint.sign != -1.0) {
      sign->fail("must be +1 or -1 (got " + format_number(joint.sign) + ")");
    }
  }
  joint.offset = deg_to_rad(j.number_or("offset_deg", 0.0, Bound::kAny));

  joint.link_mass = 0.0;
  joint.link_com = Vec3::Zero();
  if (auto link_value = j.find("link")) {
    const MapReader link = link_value->map({"mass", "com"});
    joint.link_mass = link.number("mass", Bound::kNonNegative);
    joint.link_com = link.get("com").vec3();
  }
}

/// Reads one leg; returns the sum of its link masses.
double read_leg(const Value& v, LegModel& leg, std::array<std::string, kMaxJointsPerLeg>& names,
                LegJointVec& nominal_q, std::vector<SeenName>& seen_leg_names) {
  const MapReader l = v.map({"name", "joints", "foot", "nominal_q_deg"});

  const Value name_value = l.get("name");
  const std::string name = read_unique_name(name_value, seen_leg_names, "leg");
  if (name.size() > kMaxLegNameLength) {
    name_value.fail("leg name '" + name + "' is " + std::to_string(name.size()) +
                    " characters long; at most " + std::to_string(kMaxLegNameLength) + " fit");
  }
  leg.name.fill('\0');
  name.copy(leg.name.data(), name.size());

  const Value joints_value = l.get("joints");
  const std::vector<Value> joints = joints_value.list();
  if (joints.empty() || joints.size() > static_cast<std::size_t>(kMaxJointsPerLeg)) {
    joints_value.fail("a leg has 1.." + std::to_string(kMaxJointsPerLeg) +
                      " joints (kMaxJointsPerLeg), got " + std::to_string(joints.size()));
  }
  leg.num_joints = static_cast<int>(joints.size());
  double mass = 0.0;
  std::vector<SeenName> seen_joint_names;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    read_joint(joints[i], leg.joints[i], names[i], seen_joint_names);
    mass += leg.joints[i].link_mass;
  }

  // foot: {xyz, rpy | rpy_deg, radius, contact: point | flat}: a point or sphere (radius) by
  // default; a flat sole's frame has its z axis along the sole's normal.
  const MapReader foot = l.get("foot").map({"xyz", "rpy_deg", "rpy", "radius", "contact"});
  leg.foot_xyz = foot.get("xyz").vec3();
  leg.foot_rot = read_rotation(foot);
  leg.foot_radius = foot.number_or("radius", 0.0, Bound::kNonNegative);
  leg.flat_foot = false;
  if (auto contact = foot.find("contact")) {
    const std::string kind = contact->string();
    if (kind == "flat") {
      leg.flat_foot = true;
    } else if (kind != "point") {
      contact->fail("must be point or flat (got '" + kind + "')");
    }
  }
  if (leg.flat_foot && leg.foot_radius > 0.0) {
    foot.fail_at("radius", "a flat sole has no radius (the sole frame's origin is on the ground)");
  }

  nominal_q.setZero();
  if (auto q_value = l.find("nominal_q_deg")) {
    const std::vector<double> q_deg = q_value->numbers();
    if (q_deg.size() != joints.size()) {
      q_value->fail("expected one angle per joint (" + std::to_string(joints.size()) + "), got " +
                    std::to_string(q_deg.size()));
    }
    for (std::size_t i = 0; i < q_deg.size(); ++i) {
      nominal_q[static_cast<Eigen::Index>(i)] = deg_to_rad(q_deg[i]);
    }
  }
  return mass;
}

}  // namespace

void read_robot_section(const Value& robot_value, RobotConfig& cfg) {
  const MapReader robot = robot_value.map({"name", "total_mass", "imu", "legs"});
  cfg.robot_name = read_name(robot.get("name"));
  const double total_mass = robot.number("total_mass", Bound::kPositive);
  read_pose(robot.get("imu"), cfg.robot.t_base_imu, cfg.robot.R_base_imu);

  const Value legs_value = robot.get("legs");
  const std::vector<Value> legs = legs_value.list();
  if (legs.empty() || legs.size() > static_cast<std::size_t>(kMaxLegs)) {
    legs_value.fail("a robot has 1.." + std::to_string(kMaxLegs) + " legs (kMaxLegs), got " +
                    std::to_string(legs.size()));
  }

  double link_mass_sum = 0.0;
  std::vector<SeenName> seen_leg_names;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    link_mass_sum +=
        read_leg(legs[i], cfg.robot.legs[i], cfg.joint_names[i], cfg.nominal_q[i], seen_leg_names);
  }
  if (link_mass_sum > total_mass) {
    robot.fail_at("total_mass", "total_mass (" + format_number(total_mass) +
                                    " kg) is less than the sum of the link masses (" +
                                    format_number(link_mass_sum) + " kg)");
  }
  cfg.robot.num_legs = static_cast<int>(legs.size());
  cfg.robot.total_mass = total_mass;
}

}  // namespace legato::config::detail
