// legato-urdf's import on our own robots (tests/data): the legs against KDL to 1e-9, the IMU's
// mounting, the foot contact frames, and every kind of bad URDF refused naming what is wrong.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "kdl_reference.hpp"
#include "legato/config/robot_config.hpp"
#include "legato/urdf/urdf_import.hpp"

namespace legato {
namespace {

namespace ui = urdf_import;

std::string data(const std::string& name) {
  return test::read_text(std::string(LEGATO_URDF_TEST_DATA) + "/" + name);
}

ui::ImportRequest hexapod_request() {
  ui::ImportRequest r;
  r.base_link = "base_link";
  r.imu_link = "imu_link";
  for (const char* leg : {"l1", "l2", "l3", "r1", "r2", "r3"}) {
    r.legs.push_back({leg, std::string(leg) + "_foot", ui::FootContact::kAuto});
  }
  return r;
}

ui::ImportRequest biped_request() {
  ui::ImportRequest r;
  r.base_link = "pelvis";
  r.imu_link = "imu_link";
  r.legs.push_back({"left", "l_sole", ui::FootContact::kAuto});
  r.legs.push_back({"right", "r_sole", ui::FootContact::kAuto});
  return r;
}

/// The message of the UrdfError that importing `file` for `request` throws ("" if none).
std::string import_error(const std::string& file, const ui::ImportRequest& request) {
  try {
    (void)ui::import_urdf(data(file), request, file);
  } catch (const ui::UrdfError& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfImport, HexapodLegsEqualKdlTo1e9) {
  const test::KdlComparison c =
      test::compare_with_kdl(data("hexapod.urdf"), hexapod_request(), 200);
  EXPECT_EQ(c.configurations, 6 * 200);
  EXPECT_LT(c.max_position_error, 1e-9);
  EXPECT_LT(c.max_rotation_error, 1e-9);
  EXPECT_LT(c.max_jacobian_error, 1e-9);
}

TEST(UrdfImport, FlatFootedBipedEqualsKdlTo1e9) {
  const test::KdlComparison c =
      test::compare_with_kdl(data("biped_flat.urdf"), biped_request(), 300);
  EXPECT_EQ(c.configurations, 2 * 300);
  EXPECT_LT(c.max_position_error, 1e-9);
  EXPECT_LT(c.max_rotation_error, 1e-9);
  EXPECT_LT(c.max_jacobian_error, 1e-9);
}

TEST(UrdfImport, FoldsFixedJointsAndReadsTheFeetFromTheirCollisionGeometry) {
  const ui::ImportedRobot hex = ui::import_urdf(data("hexapod.urdf"), hexapod_request(), "hex");
  ASSERT_EQ(hex.legs.size(), 6u);
  for (const ui::ImportedLeg& leg : hex.legs) {
    ASSERT_EQ(leg.joints.size(), 3u) << leg.name;  // the mount and sensor frames are folded in
    EXPECT_FALSE(leg.foot.flat);
    EXPECT_DOUBLE_EQ(leg.foot.radius, 0.012) << leg.name;  // the foot link's collision sphere
    EXPECT_EQ(leg.joints[2].continuous, leg.name == "r3") << leg.name;
  }
  // The IMU hangs from two fixed joints; its pose must not be the identity.
  EXPECT_GT(hex.imu_xyz.norm(), 1e-3);
  EXPECT_GT((hex.imu_rot - Mat3::Identity()).norm(), 1e-3);

  const ui::ImportedRobot biped = ui::import_urdf(data("biped_flat.urdf"), biped_request(), "b");
  for (const ui::ImportedLeg& leg : biped.legs) {
    EXPECT_EQ(leg.joints.size(), 6u);
    EXPECT_TRUE(leg.foot.flat) << "a box collision is a flat sole";
    EXPECT_EQ(leg.foot.radius, 0.0);
  }
  // The YAML says so, and legato's loader reads it back as a flat sole.
  const config::RobotConfig cfg = config::load_robot_config_from_string(
      ui::robot_section_yaml(biped, "biped_flat.urdf"), "biped.yaml");
  EXPECT_EQ(cfg.robot.num_legs, 2);
  EXPECT_TRUE(cfg.robot.legs[0].flat_foot);
  EXPECT_NEAR(cfg.robot.total_mass, biped.total_mass, 1e-12);

  // Asked for, a point foot it is.
  ui::ImportRequest point = biped_request();
  for (auto& leg : point.legs) leg.contact = ui::FootContact::kPoint;
  EXPECT_FALSE(ui::import_urdf(data("biped_flat.urdf"), point, "b").legs[0].foot.flat);
}

TEST(UrdfImport, NamesThatYamlWouldMisreadAreQuoted) {
  // URDF names may hold what YAML gives a meaning to (": ", " #", a quote).
  std::string xml = data("hexapod.urdf");
  const std::string from = "name=\"l1_coxa\"", to = "name=\"l1: coxa #1 &quot;a&quot;\"";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(), to);
  const ui::ImportedRobot robot = ui::import_urdf(xml, hexapod_request(), "hex");
  const config::RobotConfig cfg =
      config::load_robot_config_from_string(ui::robot_section_yaml(robot, "hex"), "quoted.yaml");
  EXPECT_EQ(cfg.joint_names[0][0], "l1: coxa #1 \"a\"");
  EXPECT_EQ(cfg.joint_names[0][1], robot.legs[0].joints[1].name);
}

TEST(UrdfImport, LinkMassesAreEveryLinkFixedToTheMovingOne) {
  const ui::ImportedRobot hex = ui::import_urdf(data("hexapod.urdf"), hexapod_request(), "hex");
  double leg_mass = 0.0;
  for (const ui::ImportedLeg& leg : hex.legs) {
    for (const ui::ImportedJoint& j : leg.joints) {
      EXPECT_GT(j.link_mass, 0.0) << j.name;
      leg_mass += j.link_mass;
    }
  }
  // The legs' links are part of the whole robot's mass, which also has the body's.
  EXPECT_GT(hex.total_mass, leg_mass);
  // hexapod.urdf: l1's knee sensor (0.02 kg, centre (0.002, 0, 0.006) in its frame) hangs from
  // the femur link (0.15 kg, centre (0.043, 0.002, -0.004)) by a fixed joint at (0.085, 0, 0),
  // pitched 0.349 rad: one link of 0.17 kg for the femur joint. r1's femur has no sensor.
  const ui::ImportedJoint& l1_femur = hex.legs[0].joints[1];
  const ui::ImportedJoint& r1_femur = hex.legs[3].joints[1];
  ASSERT_EQ(l1_femur.name, "l1_femur");
  ASSERT_EQ(r1_femur.name, "r1_femur");
  const Vec3 femur_com(0.043, 0.002, -0.004);
  const Vec3 sensor_com =
      Vec3(0.085, 0.0, 0.0) + rpy_to_matrix(0.0, 0.3490658503988659, 0.0) * Vec3(0.002, 0.0, 0.006);
  EXPECT_NEAR(l1_femur.link_mass, 0.17, 1e-12);
  EXPECT_LT((l1_femur.link_com - (0.15 * femur_com + 0.02 * sensor_com) / 0.17).norm(), 1e-12);
  EXPECT_NEAR(r1_femur.link_mass, 0.15, 1e-12);
  EXPECT_LT((r1_femur.link_com - femur_com).norm(), 1e-12);
}

TEST(UrdfImport, RefusesAKinematicLoopNamingTheLink) {
  ui::ImportRequest r;
  r.base_link = "base_link";
  r.legs.push_back({"left", "foot", ui::FootContact::kAuto});
  // urdfdom itself keeps one of the two parents silently: the import must see the loop.
  const std::string e = import_error("bad_loop.urdf", r);
  EXPECT_NE(e.find("bad_loop.urdf: link 'shin' is the child of two joints ('brace' and 'knee')"),
            std::string::npos)
      << e;
}

TEST(UrdfImport, RefusesAMissingLinkNamingIt) {
  ui::ImportRequest r;
  r.base_link = "base_link";
  r.legs.push_back({"left", "left_foot", ui::FootContact::kAuto});
  const std::string e = import_error("bad_missing_link.urdf", r);
  EXPECT_NE(e.find("ghost_link"), std::string::npos) << e;
}

TEST(UrdfImport, RefusesAPrismaticJointInALegNamingIt) {
  ui::ImportRequest r;
  r.base_link = "base_link";
  r.legs.push_back({"left", "left_foot", ui::FootContact::kAuto});
  const std::string e = import_error("bad_prismatic_leg.urdf", r);
  EXPECT_NE(e.find("left_slide"), std::string::npos) << e;
  EXPECT_NE(e.find("prismatic"), std::string::npos) << e;
}

TEST(UrdfImport, RefusesAFootThatIsNotBelowTheBase) {
  ui::ImportRequest r;
  r.base_link = "base_link";
  r.legs.push_back({"left", "left_foot", ui::FootContact::kAuto});
  const std::string e = import_error("bad_foot_not_below_base.urdf", r);
  EXPECT_NE(e.find("'left_foot' is not below the base link 'base_link'"), std::string::npos) << e;
}

TEST(UrdfImport, RefusesUnknownLinksAndSharedJoints) {
  ui::ImportRequest r = hexapod_request();
  r.legs[0].foot_link = "l1_toe";
  EXPECT_NE(import_error("hexapod.urdf", r).find("no link 'l1_toe' (the foot link)"),
            std::string::npos);
  r = hexapod_request();
  r.imu_link = "gyro";
  EXPECT_NE(import_error("hexapod.urdf", r).find("no link 'gyro' (the IMU link)"),
            std::string::npos);
  r = hexapod_request();
  r.legs[1].foot_link = r.legs[0].foot_link;  // two legs on one chain
  EXPECT_NE(import_error("hexapod.urdf", r).find("is in leg 'l1' and in leg 'l2'"),
            std::string::npos);
  r = hexapod_request();
  r.imu_link = "l1_foot";  // an IMU on a leg moves relative to the base
  EXPECT_NE(import_error("hexapod.urdf", r).find("moves relative to the base link"),
            std::string::npos);
  EXPECT_NE(import_error("hexapod.urdf", ui::ImportRequest{}).find("legs"), std::string::npos);
}

TEST(UrdfImport, RefusesWhatIsNotAUrdf) {
  for (const std::string& text : {std::string(""), std::string("<robot"), std::string("<a/>")}) {
    try {
      (void)ui::import_urdf(text, hexapod_request(), "junk.urdf");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const ui::UrdfError& e) {
      EXPECT_NE(std::string(e.what()).find("junk.urdf"), std::string::npos) << e.what();
    }
  }
}

TEST(UrdfImport, RpyReadsBackToTheSameRotationIncludingGimbalLock) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> a(-M_PI, M_PI);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Mat3 R = rpy_to_matrix(a(rng), a(rng) / 2.0, a(rng));
    const Vec3 rpy = ui::matrix_to_rpy(R);
    worst = std::max(worst, (rpy_to_matrix(rpy.x(), rpy.y(), rpy.z()) - R).cwiseAbs().maxCoeff());
  }
  // Near pitch +-90 deg roll and yaw are each known to ~1e-16 / cos(pitch) only; the import's
  // 1e-9 leaves room for that.
  EXPECT_LT(worst, 1e-10);
  // HyQ's hip frames are rpy (0, pi/2, pi): pitch at +-90 deg, where roll and yaw mix.
  for (const double pitch : {M_PI / 2.0, -M_PI / 2.0}) {
    for (const double roll : {0.0, 0.3, -2.0}) {
      const Mat3 R = rpy_to_matrix(roll, pitch, M_PI);
      const Vec3 rpy = ui::matrix_to_rpy(R);
      EXPECT_LT((rpy_to_matrix(rpy.x(), rpy.y(), rpy.z()) - R).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

}  // namespace
}  // namespace legato
