#include "kdl_reference.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <sstream>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/kinematics.hpp"

namespace legato::test {
namespace {

/// The centre of the foot link's collision sphere in its frame (zero for a flat sole, or when
/// the link has no sphere).
Vec3 sphere_centre(const urdf::ModelInterface& model, const std::string& link_name, bool flat) {
  const urdf::LinkConstSharedPtr link = model.getLink(link_name);
  if (flat || !link) return Vec3::Zero();
  for (const auto& c : link->collision_array) {
    if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
      return {c->origin.position.x, c->origin.position.y, c->origin.position.z};
    }
  }
  return Vec3::Zero();
}

}  // namespace

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

KdlComparison compare_with_kdl(const std::string& urdf_xml,
                               const urdf_import::ImportRequest& request, int samples) {
  KdlComparison out;
  const urdf_import::ImportedRobot imported =
      urdf_import::import_urdf(urdf_xml, request, "test.urdf");
  const std::string yaml = urdf_import::robot_section_yaml(imported, "test.urdf");
  const config::RobotConfig cfg = config::load_robot_config_from_string(yaml, "imported.yaml");

  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) {
    ADD_FAILURE() << "urdfdom cannot read the URDF";
    return out;
  }
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(urdf_xml, tree)) {
    ADD_FAILURE() << "KDL cannot read the URDF";
    return out;
  }
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (std::size_t l = 0; l < request.legs.size(); ++l) {
    const LegModel& leg = cfg.robot.legs[l];
    const urdf_import::ImportedFoot& foot = imported.legs[l].foot;
    KDL::Chain chain;
    if (!tree.getChain(request.base_link, request.legs[l].foot_link, chain)) {
      ADD_FAILURE() << "KDL has no chain " << request.base_link << " -> "
                    << request.legs[l].foot_link;
      continue;
    }
    EXPECT_EQ(static_cast<int>(chain.getNrOfJoints()), leg.num_joints) << leg.name_view();
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac_solver(chain);
    // KDL gives the foot link's frame; legato the foot's contact frame: the same frame for a
    // flat sole or a bare point, and for a sphere its centre, read here from the URDF itself.
    const Vec3 t_link_contact = sphere_centre(*model, request.legs[l].foot_link, foot.flat);
    for (int s = 0; s < samples; ++s) {
      LegJointVec q = LegJointVec::Zero();
      KDL::JntArray qk(chain.getNrOfJoints());
      for (int j = 0; j < leg.num_joints; ++j) {
        q[j] = angle(rng);
        qk(static_cast<unsigned>(j)) = q[j];
      }
      LegKinematics k;
      leg_forward_kinematics(leg, q, k);
      KDL::Frame f;
      fk.JntToCart(qk, f);
      KDL::Jacobian J(chain.getNrOfJoints());
      jac_solver.JntToJac(qk, J);
      Mat3 R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = f.M(r, c);
      const Vec3 p_link(f.p.x(), f.p.y(), f.p.z());
      const Vec3 p_contact = p_link + R * t_link_contact;
      // KDL's Jacobian is for the link's origin; move its reference point to the contact point.
      J.changeRefPoint(KDL::Vector(p_contact.x() - p_link.x(), p_contact.y() - p_link.y(),
                                   p_contact.z() - p_link.z()));
      out.max_position_error =
          std::max(out.max_position_error, (k.foot_position - p_contact).norm());
      out.max_rotation_error =
          std::max(out.max_rotation_error, (k.foot_rotation - R).cwiseAbs().maxCoeff());
      for (int j = 0; j < leg.num_joints; ++j) {
        for (int r = 0; r < 3; ++r) {
          out.max_jacobian_error =
              std::max(out.max_jacobian_error,
                       std::abs(k.foot_jacobian(r, j) -
                                J(static_cast<unsigned>(r), static_cast<unsigned>(j))));
          out.max_jacobian_error = std::max(
              out.max_jacobian_error, std::abs(k.joint_axes(r, j) - J(static_cast<unsigned>(r + 3),
                                                                      static_cast<unsigned>(j))));
        }
      }
      ++out.configurations;
    }
  }
  std::printf(
      "KDL check: %d configurations; largest differences: foot position %.3g m, "
      "orientation %.3g, Jacobian %.3g\n",
      out.configurations, out.max_position_error, out.max_rotation_error, out.max_jacobian_error);
  return out;
}

}  // namespace legato::test
