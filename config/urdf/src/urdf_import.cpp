#include "legato/urdf/urdf_import.hpp"

#include <urdf_model/model.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "urdf_parse.hpp"

namespace legato::urdf_import {
namespace {

using Transform = Eigen::Isometry3d;

Transform to_transform(const urdf::Pose& pose) {
  Transform t = Transform::Identity();
  const urdf::Rotation& r = pose.rotation;
  t.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  t.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

bool moves(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

urdf::LinkConstSharedPtr find_link(const urdf::ModelInterface& model, const std::string& name,
                                   const char* role, std::string_view source) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (!link) {
    throw UrdfError(std::string(source) + ": no link '" + name + "' (the " + role +
                    " link); `legato-urdf --tree` lists the links");
  }
  return link;
}

/// The joints from the root down to `link`, root first.
std::vector<urdf::JointConstSharedPtr> joints_from_root(const urdf::LinkConstSharedPtr& link) {
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent()) {
    path.push_back(l->parent_joint);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::string chain_text(const std::vector<urdf::JointConstSharedPtr>& path) {
  if (path.empty()) return "(the root itself)";
  std::string text = path.front()->parent_link_name;
  for (const auto& j : path) text += " -> " + j->child_link_name;
  return text;
}

[[noreturn]] void throw_moves_relative(const urdf::Joint& j, const std::string& from,
                                       const std::string& to, const char* what,
                                       std::string_view source) {
  std::string m(source);
  m += ": the ";
  m += what;
  m += " link '" + to + "' moves relative to the base link '" + from + "': joint '";
  m += j.name + "' (" + joint_type_name(j.type) + ") lies between them";
  throw UrdfError(m);
}

/// The transform from link `from` to link `to` (p_from = T * p_to) when only fixed joints lie
/// between them; otherwise a UrdfError naming the first joint that moves.
Transform fixed_transform(const urdf::ModelInterface& model, const std::string& from,
                          const std::string& to, const char* what, std::string_view source) {
  const auto from_path = joints_from_root(model.getLink(from));
  const auto to_path = joints_from_root(model.getLink(to));
  std::size_t common = 0;
  while (common < from_path.size() && common < to_path.size() &&
         from_path[common] == to_path[common]) {
    ++common;
  }
  Transform root_from = Transform::Identity(), root_to = Transform::Identity();
  for (std::size_t i = common; i < from_path.size(); ++i) {
    const urdf::Joint& j = *from_path[i];
    if (moves(j)) throw_moves_relative(j, from, to, what, source);
    root_from = root_from * to_transform(j.parent_to_joint_origin_transform);
  }
  for (std::size_t i = common; i < to_path.size(); ++i) {
    const urdf::Joint& j = *to_path[i];
    if (moves(j)) throw_moves_relative(j, from, to, what, source);
    root_to = root_to * to_transform(j.parent_to_joint_origin_transform);
  }
  return root_from.inverse() * root_to;
}

/// Mass and first moment (mass * centre) of `link` and of every link fixed to it, in `link`'s
/// frame (`to_frame` maps it into the caller's frame). Links past a moving joint are left out;
/// those not on `chain_next` are named in `skipped`.
void fixed_subtree_inertia(const urdf::LinkConstSharedPtr& link, const Transform& to_frame,
                           const urdf::JointConstSharedPtr& chain_next, double& mass, Vec3& moment,
                           std::vector<std::string>& skipped) {
  if (link->inertial) {
    const double m = link->inertial->mass;
    mass += m;
    moment += m * (to_frame * to_transform(link->inertial->origin).translation());
  }
  for (const auto& child : link->child_links) {
    const urdf::JointConstSharedPtr child_joint = child->parent_joint;
    if (!child_joint || child_joint == chain_next) continue;
    if (moves(*child_joint)) {
      skipped.push_back(child_joint->name);
      continue;
    }
    fixed_subtree_inertia(child,
                          to_frame * to_transform(child_joint->parent_to_joint_origin_transform),
                          chain_next, mass, moment, skipped);
  }
}

/// The contact frame of a foot: from its collision geometry (a sphere's centre and radius, or a
/// box's flat sole) or as asked.
void foot_contact(const urdf::Link& link, const Transform& joint_to_link, FootContact asked,
                  ImportedFoot& foot) {
  foot.link = link.name;
  foot.xyz = joint_to_link.translation();
  foot.rot = joint_to_link.linear();
  const urdf::Collision* sphere = nullptr;
  const urdf::Collision* box = nullptr;
  std::vector<urdf::CollisionSharedPtr> collisions = link.collision_array;
  if (collisions.empty() && link.collision) collisions.push_back(link.collision);
  for (const auto& c : collisions) {
    if (!c || !c->geometry) continue;
    if (c->geometry->type == urdf::Geometry::SPHERE && !sphere) sphere = c.get();
    if (c->geometry->type == urdf::Geometry::BOX && !box) box = c.get();
  }
  const bool flat = asked == FootContact::kFlat || (asked == FootContact::kAuto && !sphere && box);
  if (flat) {
    foot.flat = true;
    foot.contact_from = asked == FootContact::kFlat
                            ? "a flat sole at the link's frame (as asked)"
                            : "a flat sole at the link's frame (its collision is a box)";
    return;
  }
  if (sphere) {
    const auto& s = static_cast<const urdf::Sphere&>(*sphere->geometry);
    foot.xyz = (joint_to_link * to_transform(sphere->origin)).translation();
    foot.radius = s.radius;
    foot.contact_from =
        "the centre of its collision sphere, radius " + std::to_string(s.radius) + " m";
    return;
  }
  foot.contact_from =
      "a point at the link's origin (no sphere in its collision; --contact flat for a sole)";
}

ImportedLeg import_leg(const urdf::ModelInterface& model, const LegRequest& req,
                       const std::string& base, std::string_view source,
                       std::vector<std::string>& notes) {
  if (req.name.empty() || req.name.size() > 15) {
    throw UrdfError("leg name '" + req.name + "' must have 1 to 15 characters");
  }
  const urdf::LinkConstSharedPtr foot_link = find_link(model, req.foot_link, "foot", source);
  const auto from_root = joints_from_root(foot_link);
  std::size_t start = from_root.size();
  for (std::size_t i = 0; i < from_root.size(); ++i) {
    if (from_root[i]->parent_link_name == base) start = i;
  }
  if (start == from_root.size() && req.foot_link != base) {
    throw UrdfError(std::string(source) + ": leg '" + req.name + "': the foot link '" +
                    req.foot_link + "' is not below the base link '" + base +
                    "' (its chain from the root: " + chain_text(from_root) + ")");
  }
  const std::vector<urdf::JointConstSharedPtr> chain(from_root.begin() + static_cast<long>(start),
                                                     from_root.end());
  ImportedLeg leg;
  leg.name = req.name;
  Transform acc = Transform::Identity();  // the current link in the last moving joint's frame
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const urdf::Joint& j = *chain[i];
    acc = acc * to_transform(j.parent_to_joint_origin_transform);
    if (!moves(j)) continue;
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw UrdfError(std::string(source) + ": leg '" + req.name + "': joint '" + j.name + "' (" +
                      joint_type_name(j.type) + ", between '" + j.parent_link_name + "' and '" +
                      j.child_link_name +
                      "') cannot be in a leg: legato's legs take revolute and continuous joints");
    }
    if (j.mimic) {
      throw UrdfError(std::string(source) + ": leg '" + req.name + "': joint '" + j.name +
                      "' mimics '" + j.mimic->joint_name +
                      "': a leg's joints must each be measured by their own encoder");
    }
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-9)) {
      throw UrdfError(std::string(source) + ": joint '" + j.name + "' has a zero axis");
    }
    ImportedJoint out;
    out.name = j.name;
    out.continuous = j.type == urdf::Joint::CONTINUOUS;
    out.origin_xyz = acc.translation();
    out.origin_rot = acc.linear();
    out.axis = axis.normalized();
    // The next moving joint of the chain bounds this link's fixed subtree.
    urdf::JointConstSharedPtr next_moving;
    for (std::size_t k = i + 1; k < chain.size() && !next_moving; ++k) {
      if (moves(*chain[k])) next_moving = chain[k];
    }
    double mass = 0.0;
    Vec3 moment = Vec3::Zero();
    std::vector<std::string> skipped;
    fixed_subtree_inertia(model.getLink(j.child_link_name), Transform::Identity(), next_moving,
                          mass, moment, skipped);
    // The chain's own fixed links past this joint are part of this link; those past the next
    // moving joint were cut by chain_next. A moving side branch is not part of the leg's model.
    for (const std::string& name : skipped) {
      notes.push_back("leg " + req.name + ": the links past joint '" + name +
                      "' (not in the leg's chain) are left out of its gravity torques");
    }
    out.link_mass = mass;
    out.link_com = mass > 0.0 ? Vec3(moment / mass) : Vec3::Zero();
    leg.joints.push_back(out);
    acc = Transform::Identity();
  }
  if (leg.joints.empty()) {
    throw UrdfError(std::string(source) + ": leg '" + req.name +
                    "': no revolute or continuous "
                    "joint between the base link '" +
                    base + "' and the foot link '" + req.foot_link + "'");
  }
  if (leg.joints.size() > static_cast<std::size_t>(kMaxJointsPerLeg)) {
    throw UrdfError(std::string(source) + ": leg '" + req.name + "' has " +
                    std::to_string(leg.joints.size()) + " moving joints from '" + base + "' to '" +
                    req.foot_link + "'; legato's legs have at most " +
                    std::to_string(kMaxJointsPerLeg));
  }
  foot_contact(*foot_link, acc, req.contact, leg.foot);
  notes.push_back("leg " + req.name + ": foot " + req.foot_link + ": " + leg.foot.contact_from);
  return leg;
}

}  // namespace

ImportedRobot import_urdf(const std::string& urdf_xml, const ImportRequest& request,
                          std::string_view source) {
  const urdf::ModelInterfaceSharedPtr model = detail::parse_urdf(urdf_xml, source);
  if (request.legs.empty() || request.legs.size() > static_cast<std::size_t>(kMaxLegs)) {
    throw UrdfError("a robot has 1 to " + std::to_string(kMaxLegs) + " legs, got " +
                    std::to_string(request.legs.size()));
  }
  find_link(*model, request.base_link, "base", source);
  ImportedRobot robot;
  robot.name = model->getName();
  robot.base_link = request.base_link;
  robot.imu_link = request.imu_link.empty() ? request.base_link : request.imu_link;
  for (const auto& [name, link] : model->links_) {
    if (link->inertial) robot.total_mass += link->inertial->mass;
  }
  find_link(*model, robot.imu_link, "IMU", source);
  if (request.imu_link.empty()) {
    robot.notes.push_back("no IMU link given: the IMU is taken at the base link's frame");
  }
  const Transform base_imu =
      fixed_transform(*model, request.base_link, robot.imu_link, "IMU", source);
  robot.imu_xyz = base_imu.translation();
  robot.imu_rot = base_imu.linear();

  std::map<std::string, std::string> joint_owner;  // joint -> leg, to refuse shared joints
  std::set<std::string> leg_names;
  for (const LegRequest& req : request.legs) {
    if (!leg_names.insert(req.name).second) {
      throw UrdfError("leg name '" + req.name + "' is given twice");
    }
    ImportedLeg leg = import_leg(*model, req, request.base_link, source, robot.notes);
    for (const ImportedJoint& j : leg.joints) {
      auto [it, fresh] = joint_owner.emplace(j.name, leg.name);
      if (!fresh) {
        throw UrdfError(std::string(source) + ": joint '" + j.name + "' is in leg '" + it->second +
                        "' and in leg '" + leg.name +
                        "': each leg must be its own chain from the base link (is the base link "
                        "below the joint?)");
      }
    }
    robot.legs.push_back(std::move(leg));
  }
  return robot;
}

std::string describe_urdf_tree(const std::string& urdf_xml, std::string_view source) {
  const urdf::ModelInterfaceSharedPtr model = detail::parse_urdf(urdf_xml, source);
  std::string text;
  struct Item {
    urdf::LinkConstSharedPtr link;
    int depth;
  };
  std::vector<Item> stack{{model->getRoot(), 0}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    text.append(2 * static_cast<std::size_t>(item.depth), ' ');
    text += item.link->name;
    if (item.link->parent_joint) {
      text += "  (" + item.link->parent_joint->name + ", " +
              joint_type_name(item.link->parent_joint->type) + ")";
    }
    if (item.link->inertial) text += "  " + std::to_string(item.link->inertial->mass) + " kg";
    text += '\n';
    for (auto it = item.link->child_links.rbegin(); it != item.link->child_links.rend(); ++it) {
      stack.push_back({*it, item.depth + 1});
    }
  }
  return text;
}

}  // namespace legato::urdf_import
