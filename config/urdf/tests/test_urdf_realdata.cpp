// legato-urdf's import of real robots' own descriptions (../shared/data; label realdata): the
// iCub's URDF and HyQ's xacro (expanded by legato-xacro), their legs against KDL to 1e-9.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "kdl_reference.hpp"
#include "legato/urdf/urdf_import.hpp"

namespace legato {
namespace {

namespace ui = urdf_import;
const std::filesystem::path kData = LEGATO_SHARED_DATA;

void expect_equal_to_kdl(const test::KdlComparison& c, int expected) {
  EXPECT_EQ(c.configurations, expected);
  EXPECT_LT(c.max_position_error, 1e-9);
  EXPECT_LT(c.max_rotation_error, 1e-9);
  EXPECT_LT(c.max_jacobian_error, 1e-9);
}

TEST(UrdfRealData, ICubLegsEqualKdlTo1e9) {
  const std::filesystem::path urdf = kData / "icub_walking/iCubGenova04.urdf";
  if (!std::filesystem::exists(urdf)) {
    GTEST_SKIP() << "real data not found at " << urdf << " (../shared/data absent): skipped";
  }
  ui::ImportRequest r;
  r.base_link = "root_link";
  r.imu_link = "root_link_imu_frame";
  r.legs.push_back({"left", "l_sole", ui::FootContact::kFlat});
  r.legs.push_back({"right", "r_sole", ui::FootContact::kFlat});
  const std::string xml = test::read_text(urdf.string());
  expect_equal_to_kdl(test::compare_with_kdl(xml, r, 500), 2 * 500);
  const ui::ImportedRobot robot = ui::import_urdf(xml, r, urdf.string());
  for (const ui::ImportedLeg& leg : robot.legs) {
    // Hip pitch, roll, yaw, knee, ankle pitch and roll; the force/torque sensors' fixed frames
    // folded away.
    EXPECT_EQ(leg.joints.size(), 6u) << leg.name;
    EXPECT_TRUE(leg.foot.flat);
  }
  EXPECT_NEAR(robot.total_mass, 33.077, 0.001);  // the URDF's links, as icub.yaml says
}

TEST(UrdfRealData, HyqLegsFromItsXacroEqualKdlTo1e9) {
  const std::filesystem::path xacro = kData / "hyq_description/robots/hyq.urdf.xacro";
  if (!std::filesystem::exists(xacro)) {
    GTEST_SKIP() << "real data not found at " << xacro << " (../shared/data absent): skipped";
  }
  const std::string cmd = std::string("python3 ") + LEGATO_XACRO + " " + xacro.string() +
                          " --package hyq_description=" + (kData / "hyq_description").string() +
                          " -o " + LEGATO_HYQ_URDF + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ui::ImportRequest r;
  r.base_link = "trunk";
  for (const char* leg : {"LF", "RF", "LH", "RH"}) {
    std::string foot = leg;
    for (char& ch : foot) ch = static_cast<char>(std::tolower(ch));
    r.legs.push_back({leg, foot + "_foot", ui::FootContact::kAuto});
  }
  const std::string xml = test::read_text(LEGATO_HYQ_URDF);
  expect_equal_to_kdl(test::compare_with_kdl(xml, r, 500), 4 * 500);
  const ui::ImportedRobot robot = ui::import_urdf(xml, r, "hyq.urdf");
  for (const ui::ImportedLeg& leg : robot.legs) {
    EXPECT_EQ(leg.joints.size(), 3u) << leg.name;  // HAA, HFE, KFE
    EXPECT_DOUBLE_EQ(leg.foot.radius, 0.02175) << "the foot's collision sphere";
  }
}

}  // namespace
}  // namespace legato
