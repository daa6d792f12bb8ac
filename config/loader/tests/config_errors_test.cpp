// Broken configurations: each error names the file, the 1-based line and the dotted key path.
// Every broken file is the small valid one below with one edit that keeps its line numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <string_view>

#include "legato/config/load_config.hpp"

namespace legato::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// clang-format off
const std::string kBase =              // line
R"(robot:
  name: test_bot
  total_mass: 10.0
  imu: {xyz: [0, 0, 0.05]}
  legs:
    - name: A
      joints:
        - name: j1
          origin: {xyz: [0.1, 0.1, 0.0]}
          axis: [1, 0, 0]
        - name: j2
          origin: {xyz: [0, 0, -0.05]}
          axis: [0, 1, 0]
      foot: {xyz: [0, 0, -0.2], radius: 0.01}
    - name: B
      joints:
        - name: j1
          origin: {xyz: [0.1, -0.1, 0.0]}
          axis: [1, 0, 0]
        - name: j2
          origin: {xyz: [0, 0, -0.05]}
          axis: [0, 1, 0]
        - name: j3
          origin: {xyz: [0, 0, -0.2]}
          axis: [0, 1, 0]
      foot: {xyz: [0, 0, -0.2], radius: 0.01}
estimator:
  nominal_dt_s: 0.001
  bias_mode: hold
  contact:
    schmitt_low_n: 60
    schmitt_high_n: 140
)";
// clang-format on
// Lines of kBase used below.
constexpr int kLineTotalMass = 3;
constexpr int kLineImu = 4;
constexpr int kLineLegs = 5;
constexpr int kLineLeg0Joint0Axis = 10;
constexpr int kLineLeg0Foot = 14;
constexpr int kLineLeg1Name = 15;
constexpr int kLineLeg1Joint2 = 23;
constexpr int kLineLeg1Joint2Axis = 25;
constexpr int kLineEstimator = 27;
constexpr int kLineBiasMode = 29;
constexpr int kLineSchmittLow = 31;

/// kBase with the first occurrence of `from` replaced by `to`, starting the search at `line`.
std::string edit(int line, std::string_view from, std::string_view to) {
  std::size_t start = 0;
  for (int l = 1; l < line; ++l) start = kBase.find('\n', start) + 1;
  const std::size_t at = kBase.find(from, start);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in kBase after line " << line;
  if (at == std::string::npos) return kBase;
  std::string out = kBase;
  out.replace(at, from.size(), to);
  return out;
}

/// Loads `yaml` expecting a ConfigError; returns it (fails the test if loading succeeds).
ConfigError load_error(const std::string& yaml, const std::string& file = "broken.yaml") {
  try {
    (void)load_config_from_string(yaml, file);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return {"", 0, "", ""};
}

#define EXPECT_CONFIG_ERROR(error, expected_line, expected_key, message_part)   \
  do {                                                                          \
    const ConfigError& e_ = (error);                                            \
    EXPECT_EQ(e_.file(), "broken.yaml") << e_.what();                           \
    EXPECT_EQ(e_.line(), (expected_line)) << e_.what();                         \
    EXPECT_EQ(e_.key(), (expected_key)) << e_.what();                           \
    EXPECT_NE(e_.message().find(message_part), std::string::npos) << e_.what(); \
  } while (false)

TEST(ConfigErrors, BaseConfigIsValid) {
  const LegatoConfig cfg = load_config_from_string(kBase, "base.yaml");
  EXPECT_EQ(cfg.robot.num_legs, 2);
  EXPECT_EQ(cfg.robot.num_joints(), 5);
  EXPECT_EQ(cfg.robot.legs[1].name_view(), "B");
  EXPECT_TRUE(cfg.nominal_q[0].isZero(0.0));  // no nominal_q_deg: zeros
  EXPECT_EQ(cfg.robot.legs[0].joints[0].link_mass, 0.0);
}

TEST(ConfigErrors, WhatHasFileLineKeyMessage) {
  const ConfigError e = load_error(edit(kLineTotalMass, "10.0", "heavy"));
  EXPECT_STREQ(e.what(), "broken.yaml:3: robot.total_mass: expected a number, got 'heavy'");
  const ConfigError no_line("f.yaml", 0, "", "cannot open file");
  EXPECT_STREQ(no_line.what(), "f.yaml: cannot open file");
}

TEST(ConfigErrors, MissingRequiredKeyReportsTheLineOfItsMap) {
  // robot.legs[1].joints[2] without axis: the map starts at "- name: j3".
  const ConfigError e = load_error(edit(kLineLeg1Joint2Axis, "          axis: [0, 1, 0]\n", ""));
  EXPECT_CONFIG_ERROR(e, kLineLeg1Joint2, "robot.legs[1].joints[2].axis", "missing required key");

  const ConfigError foot = load_error(edit(kLineLeg0Foot, "{xyz: [0, 0, -0.2], radius", "{radius"));
  EXPECT_CONFIG_ERROR(foot, kLineLeg0Foot, "robot.legs[0].foot.xyz", "missing required key");

  const ConfigError mass = load_error(edit(kLineTotalMass, "  total_mass: 10.0\n", "  \n"));
  EXPECT_CONFIG_ERROR(mass, 2, "robot.total_mass", "missing required key");

  const ConfigError robot = load_error("estimator:\n  gravity: 9.8\n");
  EXPECT_CONFIG_ERROR(robot, 1, "robot", "missing required key");
}

TEST(ConfigErrors, WrongTypes) {
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, "10.0", "heavy")), kLineTotalMass,
                      "robot.total_mass", "expected a number");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, "10.0", "\"10.0\"")), kLineTotalMass,
                      "robot.total_mass", "quoted string");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, "10.0", "[10.0]")), kLineTotalMass,
                      "robot.total_mass", "expected a number, got a list");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, " 10.0", "")), kLineTotalMass,
                      "robot.total_mass", "expected a number, got null");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Joint0Axis, "[1, 0, 0]", "1")), kLineLeg0Joint0Axis,
                      "robot.legs[0].joints[0].axis", "expected a list of 3 numbers, got '1'");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineImu, "{xyz: [0, 0, 0.05]}", "[0, 0, 0.05]")), kLineImu,
                      "robot.imu", "expected a map");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineLeg0Foot, "{xyz: [0, 0, -0.2], radius: 0.01}", "[0, 0, -0.2]")),
      kLineLeg0Foot, "robot.legs[0].foot", "expected a map, got a list of 3 entries");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineBiasMode, "hold", "[hold]")), kLineBiasMode,
                      "estimator.bias_mode", "expected a text value");
}

TEST(ConfigErrors, ListOfWrongLength) {
  EXPECT_CONFIG_ERROR(load_error(edit(kLineImu, "[0, 0, 0.05]", "[0, 0.05]")), kLineImu,
                      "robot.imu.xyz", "expected a list of 3 numbers, got 2 entries");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Joint0Axis, "[1, 0, 0]", "[1, 0, 0, 0]")),
                      kLineLeg0Joint0Axis, "robot.legs[0].joints[0].axis", "got 4 entries");
  // A bad entry of a list is reported with its index.
  EXPECT_CONFIG_ERROR(load_error(edit(kLineImu, "[0, 0, 0.05]", "[0, x, 0.05]")), kLineImu,
                      "robot.imu.xyz[1]", "expected a number, got 'x'");
  // nominal_q_deg must have one angle per joint.
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineLeg1Name, "- name: B\n", "- name: B\n      nominal_q_deg: [0, 1]\n")),
      kLineLeg1Name + 1, "robot.legs[1].nominal_q_deg", "one angle per joint (3), got 2");
}

TEST(ConfigErrors, ImpossibleRobotValues) {
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Foot, "radius: 0.01", "radius: -0.01")),
                      kLineLeg0Foot, "robot.legs[0].foot.radius", "must be >= 0 (got -0.01)");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Joint0Axis, "[1, 0, 0]", "[0, 0, 0]")),
                      kLineLeg0Joint0Axis, "robot.legs[0].joints[0].axis",
                      "must have non-zero length");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, "10.0", "0")), kLineTotalMass,
                      "robot.total_mass", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineTotalMass, "10.0", "-.inf")), kLineTotalMass,
                      "robot.total_mass", "finite");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineImu, "0.05]", ".nan]")), kLineImu, "robot.imu.xyz[2]",
                      "finite");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg1Name, "name: B", "name: A")), kLineLeg1Name,
                      "robot.legs[1].name",
                      "duplicate leg name 'A' (first used by robot.legs[0].name at line 6)");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg1Name, "name: B", "name: ABCDEFGHIJKLMNOP")),
                      kLineLeg1Name, "robot.legs[1].name", "at most 15");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg1Joint2, "name: j3", "name: j1")), kLineLeg1Joint2,
                      "robot.legs[1].joints[2].name", "duplicate joint name 'j1'");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Joint0Axis, "axis: [1, 0, 0]",
                                      "axis: [1, 0, 0]\n          sign: 0")),
                      kLineLeg0Joint0Axis + 1, "robot.legs[0].joints[0].sign", "must be +1 or -1");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineLeg0Joint0Axis, "axis: [1, 0, 0]",
                      "axis: [1, 0, 0]\n          link: {mass: -1, com: [0, 0, 0]}")),
      kLineLeg0Joint0Axis + 1, "robot.legs[0].joints[0].link.mass", "must be >= 0");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineLeg0Joint0Axis, "axis: [1, 0, 0]",
                      "axis: [1, 0, 0]\n          link: {mass: 11, com: [0, 0, 0]}")),
      kLineTotalMass, "robot.total_mass", "sum of the link masses");
}

TEST(ConfigErrors, FlatSolesAndRotationsInRadians) {
  // rpy in radians (as legato-urdf writes it) is the same rotation as rpy_deg in degrees.
  const auto deg = load_config_from_string(
      edit(kLineImu, "{xyz: [0, 0, 0.05]}", "{xyz: [0, 0, 0.05], rpy_deg: [90, 0, -90]}"), "a");
  const auto rad = load_config_from_string(
      edit(kLineImu, "{xyz: [0, 0, 0.05]}",
           "{xyz: [0, 0, 0.05], rpy: [1.5707963267948966, 0, -1.5707963267948966]}"),
      "b");
  EXPECT_LT((deg.robot.R_base_imu - rad.robot.R_base_imu).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_CONFIG_ERROR(load_error(edit(kLineImu, "{xyz: [0, 0, 0.05]}",
                                      "{xyz: [0, 0, 0.05], rpy: [0, 0, 0], rpy_deg: [0, 0, 0]}")),
                      kLineImu, "robot.imu.rpy", "not both");
  // A flat sole: its frame's orientation, and no radius.
  const auto flat = load_config_from_string(
      edit(kLineLeg0Foot, "radius: 0.01", "rpy_deg: [180, 0, 0], contact: flat"), "c");
  EXPECT_TRUE(flat.robot.legs[0].flat_foot);
  EXPECT_FALSE(flat.robot.legs[1].flat_foot);
  EXPECT_LT((flat.robot.legs[0].foot_rot - rpy_to_matrix(M_PI, 0, 0)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineLeg0Foot, "radius: 0.01", "radius: 0.01, contact: flat")), kLineLeg0Foot,
      "robot.legs[0].foot.radius", "a flat sole has no radius");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineLeg0Foot, "radius: 0.01", "contact: wedge")),
                      kLineLeg0Foot, "robot.legs[0].foot.contact", "must be point or flat");
}

TEST(ConfigErrors, StandingDetectionIsImuOrFeet) {
  const ConfigError e = load_error(
      edit(kLineBiasMode, "bias_mode: hold", "bias_mode: hold\n  init: {standing: wobbling}"));
  EXPECT_CONFIG_ERROR(e, kLineBiasMode + 1, "estimator.init.standing", "must be 'imu' or 'feet'");
}

TEST(ConfigErrors, TooManyLegsAndJoints) {
  std::string seven_legs = "robot:\n  name: x\n  total_mass: 1\n  imu: {xyz: [0, 0, 0]}\n  legs:\n";
  for (int l = 0; l < 7; ++l) {
    seven_legs += "    - {name: L" + std::to_string(l) +
                  ", joints: [{name: j, origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0]}], foot: {xyz: "
                  "[0, 0, -0.1]}}\n";
  }
  EXPECT_CONFIG_ERROR(load_error(seven_legs), kLineLegs, "robot.legs",
                      "1..6 legs (kMaxLegs), got 7");

  const std::string no_legs =
      "robot:\n  name: x\n  total_mass: 1\n  imu: {xyz: [0, 0, 0]}\n  legs: []\n";
  EXPECT_CONFIG_ERROR(load_error(no_legs), 5, "robot.legs", "got 0");

  std::string seven_joints =
      "robot:\n  name: x\n  total_mass: 1\n  imu: {xyz: [0, 0, 0]}\n  legs:\n"
      "    - name: L\n      foot: {xyz: [0, 0, -0.1]}\n      joints:\n";
  for (int j = 0; j < 7; ++j) {
    seven_joints +=
        "        - {name: j" + std::to_string(j) + ", origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0]}\n";
  }
  EXPECT_CONFIG_ERROR(load_error(seven_joints), 8, "robot.legs[0].joints",
                      "1..6 joints (kMaxJointsPerLeg), got 7");
}

TEST(ConfigErrors, ImpossibleEstimatorValues) {
  EXPECT_CONFIG_ERROR(load_error(edit(kLineBiasMode, "hold", "sometimes")), kLineBiasMode,
                      "estimator.bias_mode", "must be 'hold' or 'estimate' (got 'sometimes')");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineSchmittLow, "60", "140")), kLineSchmittLow,
                      "estimator.contact.schmitt_low_n", "must be below schmitt_high_n");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineSchmittLow, "60", "200")), kLineSchmittLow,
                      "estimator.contact.schmitt_low_n", "must be below schmitt_high_n");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineEstimator + 1, "nominal_dt_s: 0.001",
                                      "nominal_dt_s: 0.001\n  max_dt_s: 0.0005")),
                      kLineEstimator + 2, "estimator.max_dt_s", "must be >= nominal_dt_s");
  // Only nominal_dt_s given, above the default max_dt_s: reported on nominal_dt_s.
  EXPECT_CONFIG_ERROR(load_error(edit(kLineEstimator + 1, "0.001", "0.1")), kLineEstimator + 1,
                      "estimator.nominal_dt_s", "must be >= nominal_dt_s");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineEstimator + 1, "0.001", "0")), kLineEstimator + 1,
                      "estimator.nominal_dt_s", "must be > 0");

  const auto with_estimator_line = [](const std::string& line) {
    return edit(kLineBiasMode, "  bias_mode: hold\n", "  " + line + "\n");
  };
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("history_span_s: 0")), kLineBiasMode,
                      "estimator.history_span_s", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("imu_noise: {gyro_noise_density: -1e-5}")),
                      kLineBiasMode, "estimator.imu_noise.gyro_noise_density", "must be >= 0");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("init: {stationary_duration_s: 0}")),
                      kLineBiasMode, "estimator.init.stationary_duration_s", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("init: {level_mount_from_feet: yes}")),
                      kLineBiasMode, "estimator.init.level_mount_from_feet",
                      "must be true or false");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("init: {max_mount_correction_deg: 0}")),
                      kLineBiasMode, "estimator.init.max_mount_correction_deg", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("leg_odometry: {alpha: 1.5}")), kLineBiasMode,
                      "estimator.leg_odometry.alpha", "must be in [0, 1]");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("leg_odometry: {beta: -0.1}")), kLineBiasMode,
                      "estimator.leg_odometry.beta", "must be in [0, 1]");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("leg_odometry: {min_contact_probability: 2}")),
                      kLineBiasMode, "estimator.leg_odometry.min_contact_probability",
                      "must be in [0, 1]");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("leg_odometry: {min_stance_legs: 3}")),
                      kLineBiasMode, "estimator.leg_odometry.min_stance_legs", "in 1..2");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("leg_odometry: {min_stance_legs: 1.5}")),
                      kLineBiasMode, "estimator.leg_odometry.min_stance_legs", "whole number");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("gating: {chi2_3dof: 0}")), kLineBiasMode,
                      "estimator.gating.chi2_3dof", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("gating: {chi2_6dof: .inf}")), kLineBiasMode,
                      "estimator.gating.chi2_6dof", "finite");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineSchmittLow, "schmitt_low_n: 60", "model: sigmoid")),
                      kLineSchmittLow, "estimator.contact.model",
                      "must be 'logistic' or 'schmitt'");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("gravity: 0")), kLineBiasMode,
                      "estimator.gravity", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineSchmittLow, "schmitt_low_n: 60", "force_source: feet")),
                      kLineSchmittLow, "estimator.contact.force_source",
                      "must be 'joint_torques', 'foot_sensor' or 'contact_flag'");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("gating: {max_consecutive_refusals: 50}")),
                      kLineBiasMode, "estimator.gating.max_consecutive_refusals",
                      "replaced by max_refused_s, in seconds");
  EXPECT_CONFIG_ERROR(load_error(with_estimator_line("gating: {max_refused_s: 0}")), kLineBiasMode,
                      "estimator.gating.max_refused_s", "must be > 0");
}

TEST(ImuPresets, APresetSetsTheNoiseAndRangesAndKeysBesideItOverrideIt) {
  const std::string head = kBase.substr(0, kBase.find("estimator:"));
  const LegatoConfig mti = load_config_from_string(
      head + "estimator:\n  imu_noise: {preset: xsens_mti_600}\n", "p.yaml");
  EXPECT_NEAR(mti.estimator.imu.gyro_noise_density, 0.007 * kDeg, 1e-15);  // its data sheet
  EXPECT_NEAR(mti.estimator.imu.accel_noise_density, 60e-6 * 9.80665, 1e-15);
  EXPECT_NEAR(mti.estimator.imu.gyro_bias_random_walk, 8.0 * kDeg / 3600.0 / std::sqrt(1000.0),
              1e-15);
  EXPECT_NEAR(mti.estimator.imu_limits.max_angular_rate, 2000.0 * kDeg, 1e-12);
  const LegatoConfig kvh = load_config_from_string(
      head +
          "estimator:\n  imu_noise: {preset: kvh_1775, accel_noise_density: 2.0e-3}\n"
          "  imu_limits: {max_specific_force: 50}\n",
      "p.yaml");
  EXPECT_NEAR(kvh.estimator.imu.gyro_noise_density, 3.4907e-6, 1e-9);  // 0.012 deg/sqrt(h)
  EXPECT_EQ(kvh.estimator.imu.accel_noise_density, 2.0e-3);            // the key beside it
  EXPECT_EQ(kvh.estimator.imu_limits.max_specific_force, 50.0);
  EXPECT_NEAR(kvh.estimator.imu_limits.max_angular_rate, 490.0 * kDeg, 1e-12);
  try {
    load_config_from_string(head + "estimator:\n  imu_noise: {preset: mpu6050}\n", "p.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "estimator.imu_noise.preset");
    EXPECT_NE(e.message().find("unknown IMU preset 'mpu6050' (known: xsens_mti_600,"),
              std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("bosch_bmi088"), std::string::npos);
    EXPECT_NE(e.message().find("microstrain_3dm_gx5"), std::string::npos);
  }
}

TEST(NominalPeriod, GivenOrFromTheDriversImuRate) {
  const std::string head = kBase.substr(0, kBase.find("estimator:"));
  const RobotConfig given =
      load_robot_config_from_string(head + "estimator:\n  nominal_dt_s: 0.004\n", "g.yaml");
  EXPECT_TRUE(given.nominal_dt_given);
  EXPECT_EQ(given.estimator.nominal_dt_s, 0.004);
  const RobotConfig absent = load_robot_config_from_string(head, "a.yaml");
  EXPECT_FALSE(absent.nominal_dt_given);
  // The full loader takes the IMU's configured rate when the estimator does not say.
  const LegatoConfig hyq = load_config(std::string(LEGATO_SOURCE_DIR) + "/config/hyq.yaml");
  std::string text;
  {
    std::ifstream in(std::string(LEGATO_SOURCE_DIR) + "/config/hyq.yaml");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t at = text.find("  nominal_dt_s: 0.001");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) - at + 1);
  const std::size_t rate = text.find("rate_hz: 1000");
  ASSERT_NE(rate, std::string::npos);
  text.replace(rate, 13, "rate_hz: 400");
  const LegatoConfig from_drivers = load_config_from_string(text, "hyq_400.yaml");
  EXPECT_FALSE(from_drivers.nominal_dt_given);
  EXPECT_DOUBLE_EQ(from_drivers.estimator.nominal_dt_s, 1.0 / 400.0);
  EXPECT_TRUE(hyq.nominal_dt_given);
  EXPECT_EQ(hyq.estimator.nominal_dt_s, 0.001);
}

TEST(RobotConfig, TheRobotAndEstimatorAloneAsLoadConfigReadsThem) {
  // Another section the robot config does not read (drivers) may be there and be anything the
  // full loader would refuse; the robot and estimator are load_config's.
  const LegatoConfig full = load_config_from_string(kBase, "base.yaml");
  const RobotConfig robot = load_robot_config_from_string(kBase, "base.yaml");
  EXPECT_EQ(robot.robot_name, full.robot_name);
  EXPECT_EQ(robot.robot.num_legs, full.robot.num_legs);
  EXPECT_EQ(robot.robot.legs[1].joints[2].axis, full.robot.legs[1].joints[2].axis);
  EXPECT_EQ(robot.joint_names[1][2], full.joint_names[1][2]);
  EXPECT_EQ(robot.estimator.contact.schmitt_low_n, full.estimator.contact.schmitt_low_n);
  EXPECT_EQ(robot.estimator.nominal_dt_s, full.estimator.nominal_dt_s);
  const RobotConfig with_drivers =
      load_robot_config_from_string(kBase + "drivers: {buses: 7}\n", "d.yaml");
  EXPECT_EQ(with_drivers.robot.num_legs, full.robot.num_legs);
  // Its own sections are checked as strictly: file, line and key.
  try {
    load_robot_config_from_string(edit(kLineTotalMass, "10.0", "heavy"), "r.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), kLineTotalMass);
    EXPECT_EQ(e.key(), "robot.total_mass");
  }
  EXPECT_THROW(load_robot_config_from_string("robot: {}\nsensors: {}\n", "u.yaml"), ConfigError);
}

TEST(ConfigErrors, UnknownKeys) {
  const ConfigError typo = load_error(edit(kLineLeg0Joint0Axis, "axis:", "axsi:"));
  EXPECT_CONFIG_ERROR(typo, kLineLeg0Joint0Axis, "robot.legs[0].joints[0].axsi",
                      "unknown key 'axsi' (did you mean 'axis'?)");
  EXPECT_CONFIG_ERROR(load_error(edit(kLineSchmittLow, "schmitt_low_n", "schmit_low_n")),
                      kLineSchmittLow, "estimator.contact.schmit_low_n",
                      "did you mean 'schmitt_low_n'");
  EXPECT_CONFIG_ERROR(load_error(kBase + "sensors: {}\n"), kLineSchmittLow + 2, "sensors",
                      "unknown key 'sensors' (allowed here: robot, estimator, drivers");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kLineBiasMode, "bias_mode: hold", "bias_mode: hold\n  bias_mode: estimate")),
      kLineBiasMode + 1, "estimator.bias_mode", "duplicate key (first given at line 29)");
}

TEST(ConfigErrors, YamlSyntaxErrorHasItsLine) {
  // Line 3 is indented one space too far.
  const ConfigError e = load_error(edit(kLineTotalMass, "  total_mass", "   total_mass"));
  EXPECT_EQ(e.file(), "broken.yaml");
  EXPECT_EQ(e.line(), kLineTotalMass) << e.what();
  EXPECT_EQ(e.key(), "");
  EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();

  const ConfigError flow = load_error(edit(kLineImu, "0.05]}", "0.05}"));
  EXPECT_EQ(flow.line(), kLineImu) << flow.what();
  EXPECT_NE(flow.message().find("YAML syntax error"), std::string::npos) << flow.what();

  const ConfigError two_docs = load_error(kBase + "---\nrobot: {}\n");
  EXPECT_EQ(two_docs.line(), kLineSchmittLow + 3) << two_docs.what();
  EXPECT_NE(two_docs.message().find("one YAML document"), std::string::npos);

  const ConfigError empty = load_error("# nothing here\n");
  EXPECT_EQ(empty.line(), 0);
  EXPECT_NE(empty.message().find("empty"), std::string::npos);

  const ConfigError scalar = load_error("just text\n");
  EXPECT_EQ(scalar.line(), 1);
  EXPECT_NE(scalar.message().find("expected a map"), std::string::npos);
}

TEST(ConfigErrors, MissingFile) {
  const std::string path = "/nonexistent/legato/hyq.yaml";
  try {
    (void)load_config(path);
    FAIL() << "loaded a missing file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
    EXPECT_NE(e.message().find("cannot open file"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot open file", 0), 0u) << e.what();
  }
}

TEST(ConfigErrors, BrokenFileOnDisk) {
  const std::string path =
      std::string(LEGATO_SOURCE_DIR "/config/loader/tests/data/unknown_key.yaml");
  try {
    (void)load_config(path);
    FAIL() << "loaded " << path;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 12) << e.what();
    EXPECT_EQ(e.key(), "robot.legs[0].joints[0].axsi");
  }
}

TEST(ConfigOptional, DefaultsAndNullSections) {
  // "estimator:" with nothing below, or missing sub-sections: all defaults.
  const std::string yaml =
      edit(kLineEstimator, kBase.substr(kBase.find("estimator:")), "estimator:\n");
  const LegatoConfig cfg = load_config_from_string(yaml, "null_estimator.yaml");
  const EstimatorParams d{};
  EXPECT_EQ(cfg.estimator.gravity, d.gravity);
  EXPECT_EQ(cfg.estimator.contact.schmitt_high_n, d.contact.schmitt_high_n);
  // Joints: sign 1, offset 0, no link, rpy 0 when left out.
  const JointModel& j = cfg.robot.legs[0].joints[0];
  EXPECT_EQ(j.sign, 1.0);
  EXPECT_EQ(j.offset, 0.0);
  EXPECT_EQ(j.link_mass, 0.0);
  EXPECT_EQ(j.origin_rot, Mat3::Identity());
}

TEST(ConfigOptional, EveryEstimatorKeyReachesItsField) {
  const std::string estimator = R"(estimator:
  gravity: 9.81
  nominal_dt_s: 0.002
  max_dt_s: 0.02
  history_span_s: 5.0
  bias_mode: estimate
  imu_noise:
    gyro_noise_density: 1.1e-4
    accel_noise_density: 1.2e-3
    gyro_bias_random_walk: 1.3e-6
    accel_bias_random_walk: 1.4e-5
  init:
    stationary_duration_s: 3.0
    max_gyro_std: 0.03
    max_accel_std: 0.4
    standing: feet
    max_feet_motion_m: 0.03
    sigma_position: 0.002
    sigma_velocity: 0.06
    sigma_roll_pitch_deg: 2.0
    sigma_yaw_deg: 0.5
    sigma_accel_bias: 0.03
    sigma_gyro_bias: 0.002
    level_mount_from_feet: true
    max_mount_correction_deg: 2.0
    min_feet_spread_m: 0.2
  contact:
    force_source: foot_sensor
    model: schmitt
    beta0: -5.0
    beta1: 0.05
    schmitt_low_n: 50
    schmitt_high_n: 150
    impact_force_rate: 30000
    impact_hold_s: 0.02
  leg_odometry:
    sigma0: 0.03
    alpha: 0.8
    beta: 0.4
    impact_sigma: 0.2
    spread_gain: 2.0
    joint_velocity_noise: 0.02
    min_contact_probability: 0.3
    min_stance_legs: 2
    max_speed: 4.0
    slip_gate: 0.3
    sole_rate_sigma: 0.07
    sole_max_rate: 0.9
  gating: {chi2_1dof: 6.63, chi2_3dof: 11.34, chi2_4dof: 13.28, chi2_6dof: 16.81, max_refused_s: 0.02}
  corrections: {max_refilter_steps_per_tick: 12, future_tolerance_s: 0.1, max_in_flight: 32, aicp_fusion: position_yaw}
  imu_limits: {max_angular_rate: 20.0, max_specific_force: 150.0}
)";
  const std::string yaml = kBase.substr(0, kBase.find("estimator:")) + estimator;
  const EstimatorParams p = load_config_from_string(yaml, "all_keys.yaml").estimator;
  EXPECT_EQ(p.gravity, 9.81);
  EXPECT_EQ(p.nominal_dt_s, 0.002);
  EXPECT_EQ(p.max_dt_s, 0.02);
  EXPECT_EQ(p.history_span_s, 5.0);
  EXPECT_EQ(p.bias_mode, BiasMode::kEstimate);
  EXPECT_EQ(p.imu.gyro_noise_density, 1.1e-4);
  EXPECT_EQ(p.imu.accel_noise_density, 1.2e-3);
  EXPECT_EQ(p.imu.gyro_bias_random_walk, 1.3e-6);
  EXPECT_EQ(p.imu.accel_bias_random_walk, 1.4e-5);
  EXPECT_EQ(p.init.stationary_duration_s, 3.0);
  EXPECT_EQ(p.init.max_gyro_std, 0.03);
  EXPECT_EQ(p.init.max_accel_std, 0.4);
  EXPECT_EQ(p.init.standing, StandingDetection::kFeet);
  EXPECT_EQ(p.init.max_feet_motion_m, 0.03);
  EXPECT_EQ(p.init.sigma_position, 0.002);
  EXPECT_EQ(p.init.sigma_velocity, 0.06);
  EXPECT_DOUBLE_EQ(p.init.sigma_roll_pitch, 2.0 * kDeg);
  EXPECT_DOUBLE_EQ(p.init.sigma_yaw, 0.5 * kDeg);
  EXPECT_EQ(p.init.sigma_accel_bias, 0.03);
  EXPECT_EQ(p.init.sigma_gyro_bias, 0.002);
  EXPECT_TRUE(p.init.level_mount_from_feet);
  EXPECT_DOUBLE_EQ(p.init.max_mount_correction, 2.0 * kDeg);
  EXPECT_EQ(p.init.min_feet_spread_m, 0.2);
  EXPECT_EQ(p.contact.force_source, ContactForceSource::kFootSensor);
  EXPECT_EQ(p.contact.model, ContactModel::kSchmittTrigger);
  EXPECT_EQ(p.contact.beta0, -5.0);
  EXPECT_EQ(p.contact.beta1, 0.05);
  EXPECT_EQ(p.contact.schmitt_low_n, 50.0);
  EXPECT_EQ(p.contact.schmitt_high_n, 150.0);
  EXPECT_EQ(p.contact.impact_force_rate, 30000.0);
  EXPECT_EQ(p.contact.impact_hold_s, 0.02);
  EXPECT_EQ(p.leg_odometry.sigma0, 0.03);
  EXPECT_EQ(p.leg_odometry.alpha, 0.8);
  EXPECT_EQ(p.leg_odometry.beta, 0.4);
  EXPECT_EQ(p.leg_odometry.impact_sigma, 0.2);
  EXPECT_EQ(p.leg_odometry.spread_gain, 2.0);
  EXPECT_EQ(p.leg_odometry.joint_velocity_noise, 0.02);
  EXPECT_EQ(p.leg_odometry.min_contact_probability, 0.3);
  EXPECT_EQ(p.leg_odometry.min_stance_legs, 2);
  EXPECT_EQ(p.leg_odometry.max_speed, 4.0);
  EXPECT_EQ(p.leg_odometry.slip_gate, 0.3);
  EXPECT_EQ(p.leg_odometry.sole_rate_sigma, 0.07);
  EXPECT_EQ(p.leg_odometry.sole_max_rate, 0.9);
  EXPECT_EQ(p.gating.chi2_1dof, 6.63);
  EXPECT_EQ(p.gating.chi2_3dof, 11.34);
  EXPECT_EQ(p.gating.chi2_6dof, 16.81);
  EXPECT_EQ(p.gating.max_refused_s, 0.02);
  EXPECT_EQ(p.gating.chi2_4dof, 13.28);
  EXPECT_EQ(p.corrections.max_refilter_steps_per_tick, 12);
  EXPECT_EQ(p.corrections.future_tolerance_s, 0.1);
  EXPECT_EQ(p.corrections.max_in_flight, 32);
  EXPECT_EQ(p.corrections.aicp_fusion, AicpFusion::kPositionYaw);
  EXPECT_EQ(p.imu_limits.max_angular_rate, 20.0);
  EXPECT_EQ(p.imu_limits.max_specific_force, 150.0);
}

TEST(ConfigErrors, ImpossibleCorrectionValues) {
  const std::string head = kBase.substr(0, kBase.find("estimator:"));
  auto error_of = [&](const std::string& corrections) -> std::string {
    try {
      load_config_from_string(head + "estimator:\n  corrections: {" + corrections + "}\n",
                              "c.yaml");
    } catch (const ConfigError& e) {
      return e.key() + ": " + e.message();
    }
    return "loaded";
  };
  // B = 1 could never catch up (one new entry per tick).
  EXPECT_NE(error_of("max_refilter_steps_per_tick: 1")
                .find("estimator.corrections.max_refilter_steps_per_tick"),
            std::string::npos);
  EXPECT_NE(
      error_of("aicp_fusion: sometimes").find("must be 'position_orientation' or 'position_yaw'"),
      std::string::npos);
  EXPECT_NE(error_of("max_in_flight: 0").find("estimator.corrections.max_in_flight"),
            std::string::npos);
  EXPECT_NE(error_of("future_tolerance_s: -1").find("estimator.corrections.future_tolerance_s"),
            std::string::npos);
  EXPECT_NE(error_of("future_tolerance_s: 100").find("must be at most 10 s"), std::string::npos);
}

TEST(ConfigOptional, JointDetails) {
  const std::string yaml = edit(kLineLeg0Joint0Axis, "          axis: [1, 0, 0]\n",
                                "          axis: [0, 0, 2]\n"
                                "          sign: -1\n"
                                "          offset_deg: 90\n"
                                "          link: {mass: 1.5, com: [0.01, 0.02, 0.03]}\n");
  const std::string with_rpy = edit(kLineLeg0Joint0Axis - 1, "{xyz: [0.1, 0.1, 0.0]}",
                                    "{xyz: [0.1, 0.1, 0.0], rpy_deg: [10, 20, 30]}");
  const LegatoConfig cfg = load_config_from_string(yaml, "joint.yaml");
  const JointModel& j = cfg.robot.legs[0].joints[0];
  EXPECT_EQ(j.axis, Vec3(0, 0, 1));  // normalised
  EXPECT_EQ(j.sign, -1.0);
  EXPECT_DOUBLE_EQ(j.offset, std::numbers::pi / 2);
  EXPECT_EQ(j.link_mass, 1.5);
  EXPECT_EQ(j.link_com, Vec3(0.01, 0.02, 0.03));
  const LegatoConfig rot = load_config_from_string(with_rpy, "rpy.yaml");
  EXPECT_TRUE(rot.robot.legs[0].joints[0].origin_rot.isApprox(
      rpy_to_matrix(10 * kDeg, 20 * kDeg, 30 * kDeg), 1e-15));
}

}  // namespace
}  // namespace legato::config
