// The shipped configurations load and carry the numbers their comments promise.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "legato/config/load_config.hpp"

namespace legato::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string source_path(const std::string& relative) {
  return std::string(LEGATO_SOURCE_DIR "/") + relative;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_vec3(const Vec3& actual, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(actual.x(), x);
  EXPECT_DOUBLE_EQ(actual.y(), y);
  EXPECT_DOUBLE_EQ(actual.z(), z);
}

TEST(HyqConfig, LoadsLegsJointsAndNames) {
  const std::string path = source_path("config/hyq.yaml");
  const LegatoConfig cfg = load_config(path);
  EXPECT_EQ(cfg.source_file, path);
  EXPECT_EQ(cfg.robot_name, "hyq");
  ASSERT_EQ(cfg.robot.num_legs, 4);
  EXPECT_EQ(cfg.robot.num_joints(), 12);
  const char* leg_names[] = {"LF", "RF", "LH", "RH"};
  for (int l = 0; l < 4; ++l) {
    const auto li = static_cast<std::size_t>(l);
    const LegModel& leg = cfg.robot.legs[li];
    EXPECT_EQ(leg.name_view(), leg_names[l]);
    EXPECT_EQ(leg.name[15], '\0');
    ASSERT_EQ(leg.num_joints, 3);
    EXPECT_EQ(cfg.joint_names[li][0], "HAA");
    EXPECT_EQ(cfg.joint_names[li][1], "HFE");
    EXPECT_EQ(cfg.joint_names[li][2], "KFE");
    EXPECT_EQ(cfg.joint_names[li][3], "");
  }
}

TEST(HyqConfig, Geometry) {
  const LegatoConfig cfg = load_config(source_path("config/hyq.yaml"));
  const double sx[] = {1, 1, -1, -1};
  const double sy[] = {1, -1, 1, -1};
  for (std::size_t l = 0; l < 4; ++l) {
    SCOPED_TRACE(l);
    const LegModel& leg = cfg.robot.legs[l];
    const JointModel& haa = leg.joints[0];
    const JointModel& hfe = leg.joints[1];
    const JointModel& kfe = leg.joints[2];
    expect_vec3(haa.origin_xyz, sx[l] * 0.3735, sy[l] * 0.207, 0.0);
    expect_vec3(hfe.origin_xyz, 0.0, 0.0, -0.08);
    expect_vec3(kfe.origin_xyz, 0.0, 0.0, -0.35);
    expect_vec3(leg.foot_xyz, 0.0, 0.0, -0.346);
    EXPECT_DOUBLE_EQ(leg.foot_radius, 0.02175);
    expect_vec3(haa.axis, 1, 0, 0);
    expect_vec3(hfe.axis, 0, 1, 0);
    expect_vec3(kfe.axis, 0, 1, 0);
    for (int j = 0; j < 3; ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      EXPECT_TRUE(joint.origin_rot.isApprox(Mat3::Identity(), 1e-15));
      EXPECT_EQ(joint.sign, 1.0);
      EXPECT_EQ(joint.offset, 0.0);
    }
    EXPECT_DOUBLE_EQ(haa.link_mass, 2.9);
    EXPECT_DOUBLE_EQ(hfe.link_mass, 2.6);
    EXPECT_DOUBLE_EQ(kfe.link_mass, 0.9);
    expect_vec3(haa.link_com, 0, 0, -0.04);
    expect_vec3(hfe.link_com, 0, 0, -0.15);
    expect_vec3(kfe.link_com, 0, 0, -0.13);
  }
  EXPECT_DOUBLE_EQ(cfg.robot.total_mass, 86.8);
  expect_vec3(cfg.robot.t_base_imu, 0.0, 0.0, 0.08);
  EXPECT_TRUE(cfg.robot.R_base_imu.isApprox(Mat3::Identity(), 1e-15));
}

TEST(HyqConfig, NominalPostureInRadians) {
  const LegatoConfig cfg = load_config(source_path("config/hyq.yaml"));
  for (std::size_t l = 0; l < 4; ++l) {
    SCOPED_TRACE(l);
    const double s = l < 2 ? 1.0 : -1.0;  // front legs, then hind legs
    const LegJointVec& q = cfg.nominal_q[l];
    EXPECT_DOUBLE_EQ(q[0], 0.0);
    EXPECT_DOUBLE_EQ(q[1], s * 35.0 * kDeg);
    EXPECT_DOUBLE_EQ(q[2], -s * 70.0 * kDeg);
    for (Eigen::Index j = 3; j < kMaxJointsPerLeg; ++j) EXPECT_EQ(q[j], 0.0);
  }
  for (std::size_t l = 4; l < static_cast<std::size_t>(kMaxLegs); ++l) {
    EXPECT_TRUE(cfg.nominal_q[l].isZero(0.0));
  }
}

TEST(HyqConfig, EstimatorSectionEqualsParamsDefaults) {
  const LegatoConfig cfg = load_config(source_path("config/hyq.yaml"));
  const EstimatorParams d{};
  const EstimatorParams& p = cfg.estimator;
  EXPECT_EQ(p.gravity, d.gravity);
  EXPECT_EQ(p.nominal_dt_s, d.nominal_dt_s);
  EXPECT_EQ(p.max_dt_s, d.max_dt_s);
  EXPECT_EQ(p.history_span_s, d.history_span_s);
  EXPECT_EQ(p.bias_mode, d.bias_mode);
  EXPECT_EQ(p.imu.gyro_noise_density, d.imu.gyro_noise_density);
  EXPECT_EQ(p.imu.accel_noise_density, d.imu.accel_noise_density);
  EXPECT_EQ(p.imu.gyro_bias_random_walk, d.imu.gyro_bias_random_walk);
  EXPECT_EQ(p.imu.accel_bias_random_walk, d.imu.accel_bias_random_walk);
  EXPECT_EQ(p.init.stationary_duration_s, d.init.stationary_duration_s);
  EXPECT_EQ(p.init.max_gyro_std, d.init.max_gyro_std);
  EXPECT_EQ(p.init.max_accel_std, d.init.max_accel_std);
  EXPECT_EQ(p.init.sigma_position, d.init.sigma_position);
  EXPECT_EQ(p.init.sigma_velocity, d.init.sigma_velocity);
  // Written in degrees in the file: equal up to the rounding of the conversion.
  EXPECT_DOUBLE_EQ(p.init.sigma_roll_pitch, d.init.sigma_roll_pitch);
  EXPECT_DOUBLE_EQ(p.init.sigma_yaw, d.init.sigma_yaw);
  EXPECT_EQ(p.init.sigma_accel_bias, d.init.sigma_accel_bias);
  EXPECT_EQ(p.init.sigma_gyro_bias, d.init.sigma_gyro_bias);
  // HyQ starts standing on level ground: its IMU mount is levelled from the feet (off by default).
  EXPECT_TRUE(p.init.level_mount_from_feet);
  EXPECT_FALSE(d.init.level_mount_from_feet);
  EXPECT_DOUBLE_EQ(p.init.max_mount_correction, d.init.max_mount_correction);
  EXPECT_EQ(p.init.min_feet_spread_m, d.init.min_feet_spread_m);
  EXPECT_EQ(p.contact.model, d.contact.model);
  EXPECT_EQ(p.contact.beta0, d.contact.beta0);
  EXPECT_EQ(p.contact.beta1, d.contact.beta1);
  EXPECT_EQ(p.contact.schmitt_low_n, d.contact.schmitt_low_n);
  EXPECT_EQ(p.contact.schmitt_high_n, d.contact.schmitt_high_n);
  EXPECT_EQ(p.contact.impact_force_rate, d.contact.impact_force_rate);
  EXPECT_EQ(p.contact.impact_hold_s, d.contact.impact_hold_s);
  EXPECT_EQ(p.leg_odometry.sigma0, d.leg_odometry.sigma0);
  EXPECT_EQ(p.leg_odometry.alpha, d.leg_odometry.alpha);
  EXPECT_EQ(p.leg_odometry.beta, d.leg_odometry.beta);
  EXPECT_EQ(p.leg_odometry.impact_sigma, d.leg_odometry.impact_sigma);
  EXPECT_EQ(p.leg_odometry.spread_gain, d.leg_odometry.spread_gain);
  EXPECT_EQ(p.leg_odometry.joint_velocity_noise, d.leg_odometry.joint_velocity_noise);
  EXPECT_EQ(p.leg_odometry.min_contact_probability, d.leg_odometry.min_contact_probability);
  EXPECT_EQ(p.leg_odometry.min_stance_legs, d.leg_odometry.min_stance_legs);
  EXPECT_EQ(p.leg_odometry.max_speed, d.leg_odometry.max_speed);
  EXPECT_EQ(p.leg_odometry.slip_gate, d.leg_odometry.slip_gate);
  EXPECT_EQ(p.gating.chi2_1dof, d.gating.chi2_1dof);
  EXPECT_EQ(p.gating.chi2_3dof, d.gating.chi2_3dof);
  EXPECT_EQ(p.gating.chi2_6dof, d.gating.chi2_6dof);
  EXPECT_EQ(p.gating.max_refused_s, d.gating.max_refused_s);
  EXPECT_EQ(p.gating.chi2_4dof, d.gating.chi2_4dof);
  EXPECT_EQ(p.corrections.max_refilter_steps_per_tick, d.corrections.max_refilter_steps_per_tick);
  EXPECT_EQ(p.corrections.future_tolerance_s, d.corrections.future_tolerance_s);
  EXPECT_EQ(p.corrections.max_in_flight, d.corrections.max_in_flight);
  EXPECT_EQ(p.corrections.aicp_fusion, d.corrections.aicp_fusion);
  EXPECT_EQ(p.imu_limits.max_angular_rate, d.imu_limits.max_angular_rate);
  EXPECT_EQ(p.imu_limits.max_specific_force, d.imu_limits.max_specific_force);
}

TEST(HyqConfig, FromStringGivesTheSameModel) {
  const std::string path = source_path("config/hyq.yaml");
  const LegatoConfig a = load_config(path);
  const LegatoConfig b = load_config_from_string(read_text(path), "hyq-copy.yaml");
  EXPECT_EQ(b.source_file, "hyq-copy.yaml");
  ASSERT_EQ(a.robot.num_legs, b.robot.num_legs);
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_EQ(a.robot.legs[l].foot_xyz, b.robot.legs[l].foot_xyz);
    EXPECT_EQ(a.robot.legs[l].joints[0].origin_xyz, b.robot.legs[l].joints[0].origin_xyz);
    EXPECT_EQ(a.nominal_q[l], b.nominal_q[l]);
  }
}

TEST(HyqConfig, DriversSectionIsTheDefaultLayout) {
  const LegatoConfig cfg = load_config(source_path("config/hyq.yaml"));
  EXPECT_TRUE(cfg.has_drivers_section);
  // The file writes out DriversConfig's default, field by field.
  EXPECT_EQ(cfg.drivers, drivers::DriversConfig{});
  const drivers::DriversConfig& d = cfg.drivers;
  ASSERT_EQ(d.buses.size(), 5u);
  const char* interfaces[] = {"can0", "can1", "can2", "can3", "can4"};
  for (std::size_t b = 0; b < 5; ++b) EXPECT_EQ(d.buses[b].interface, interfaces[b]);
  EXPECT_TRUE(d.buses[0].fd);
  EXPECT_EQ(d.imu.protocol, drivers::ImuProtocol::kLegatoFd);
  ASSERT_EQ(d.joints.mit.size(), 12u);
  for (const drivers::MitMotorConfig& m : d.joints.mit) {
    // Leg l (robot order LF, RF, LH, RH) on bus l + 1 (can1..can4), motor ids 1..3 by joint.
    EXPECT_EQ(m.map.bus, m.map.leg + 1);
    EXPECT_EQ(m.motor_id, m.map.joint + 1);
  }
}

TEST(HyqCanopenExample, LoadsHyqWithCanopenDrivesAndAnXsens) {
  const LegatoConfig cfg = load_config(source_path("config/examples/hyq_canopen.yaml"));
  const LegatoConfig hyq = load_config(source_path("config/hyq.yaml"));
  // The compact robot section is HyQ's.
  EXPECT_EQ(cfg.robot_name, hyq.robot_name);
  ASSERT_EQ(cfg.robot.num_legs, hyq.robot.num_legs);
  EXPECT_EQ(cfg.robot.total_mass, hyq.robot.total_mass);
  EXPECT_EQ(cfg.robot.t_base_imu, hyq.robot.t_base_imu);
  for (std::size_t l = 0; l < 4; ++l) {
    const LegModel& a = cfg.robot.legs[l];
    const LegModel& b = hyq.robot.legs[l];
    EXPECT_EQ(a.name_view(), b.name_view());
    ASSERT_EQ(a.num_joints, b.num_joints);
    EXPECT_EQ(a.foot_xyz, b.foot_xyz);
    EXPECT_EQ(a.foot_radius, b.foot_radius);
    EXPECT_EQ(cfg.nominal_q[l], hyq.nominal_q[l]);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(a.joints[j].origin_xyz, b.joints[j].origin_xyz);
      EXPECT_EQ(a.joints[j].axis, b.joints[j].axis);
      EXPECT_EQ(a.joints[j].sign, b.joints[j].sign);
      EXPECT_EQ(a.joints[j].link_mass, b.joints[j].link_mass);
      EXPECT_EQ(a.joints[j].link_com, b.joints[j].link_com);
      EXPECT_EQ(cfg.joint_names[l][j], hyq.joint_names[l][j]);
    }
  }
  const drivers::DriversConfig& d = cfg.drivers;
  ASSERT_EQ(d.buses.size(), 5u);
  EXPECT_EQ(d.buses[0].timestamps, drivers::RxTimestamps::kHardware);
  EXPECT_EQ(d.buses[1].rx_buffer_bytes, 2097152);
  EXPECT_EQ(d.imu.protocol, drivers::ImuProtocol::kXsensMti);
  // The xsens block writes out the vendor defaults, with the status word added.
  drivers::XsensMtiConfig xsens;
  xsens.use_status_word = true;
  xsens.max_angular_rate = 34.9;
  xsens.max_specific_force = 98.0;
  EXPECT_EQ(d.imu.xsens, xsens);
  EXPECT_EQ(d.joints.protocol, drivers::JointProtocol::kCanopen402);
  ASSERT_EQ(d.joints.canopen.size(), 12u);
  for (const drivers::Cia402DriveConfig& c : d.joints.canopen) {
    EXPECT_EQ(c.map.bus, c.map.leg + 1);                          // one bus per leg
    EXPECT_EQ(c.map.direction, c.map.leg % 2 == 0 ? 1.0 : -1.0);  // right legs mirrored
    EXPECT_EQ(c.map.gear_ratio, 10.0);
    EXPECT_EQ(c.counts_per_rev, 131072.0);
    EXPECT_EQ(c.rated_torque_nm, 2.0);
    EXPECT_EQ(c.tpdos[0].cob_id, 0x180u + c.node_id);
  }
  EXPECT_DOUBLE_EQ(d.joints.canopen[8].map.position_offset, 5.0 * kDeg);
  const drivers::Cia402DriveConfig& rh_kfe = d.joints.canopen[11];
  EXPECT_EQ(rh_kfe.tpdos[1].cob_id, 0x3E3u);
  EXPECT_EQ(rh_kfe.tpdos[0].entries[1], (drivers::PdoEntry{drivers::Cia402Object::kPositionActual,
                                                           drivers::PdoType::kInt32, 2}));
}

TEST(HexapodConfig, LoadsSixLegsOfSixJoints) {
  const LegatoConfig cfg = load_config(source_path("config/examples/hexapod_6x6.yaml"));
  EXPECT_EQ(cfg.robot_name, "hexapod_6x6");
  ASSERT_EQ(cfg.robot.num_legs, kMaxLegs);
  EXPECT_EQ(cfg.robot.num_joints(), kMaxLegs * kMaxJointsPerLeg);
  const char* names[] = {"L1", "L2", "L3", "R1", "R2", "R3"};
  for (std::size_t l = 0; l < 6; ++l) {
    SCOPED_TRACE(l);
    const LegModel& leg = cfg.robot.legs[l];
    EXPECT_EQ(leg.name_view(), names[l]);
    ASSERT_EQ(leg.num_joints, kMaxJointsPerLeg);
    for (const JointModel& j : leg.joints) {
      EXPECT_NEAR(j.axis.norm(), 1.0, 1e-15);  // every axis is unit length after loading
      EXPECT_NEAR((j.origin_rot.transpose() * j.origin_rot - Mat3::Identity()).norm(), 0.0, 1e-14);
    }
    // The oblique axis [1, 1, 0] of the tibia joint, normalised.
    const Vec3& oblique = leg.joints[4].axis;
    EXPECT_NEAR(oblique.x(), std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(oblique.y(), std::sqrt(0.5), 1e-15);
    EXPECT_EQ(oblique.z(), 0.0);
    // Rotated joint frames: the first joint is yawed outwards, the tibia pitched and yawed.
    const double yaw[] = {45, 90, 135, -45, -90, -135};
    EXPECT_TRUE(leg.joints[0].origin_rot.isApprox(rpy_to_matrix(0, 0, yaw[l] * kDeg), 1e-14));
    EXPECT_TRUE(leg.joints[4].origin_rot.isApprox(rpy_to_matrix(0, -20 * kDeg, 5 * kDeg), 1e-14));
    // Mirrored drives on the right side.
    EXPECT_EQ(leg.joints[0].sign, l < 3 ? 1.0 : -1.0);
    EXPECT_DOUBLE_EQ(leg.joints[4].offset, -10 * kDeg);
    EXPECT_DOUBLE_EQ(leg.foot_radius, 0.015);
    EXPECT_DOUBLE_EQ(cfg.nominal_q[l][3], -45 * kDeg);
  }
  EXPECT_TRUE(cfg.robot.R_base_imu.isApprox(
      rpy_to_matrix(std::numbers::pi, 0, 0.5 * std::numbers::pi), 1e-14));
  // No estimator section: every parameter keeps its default.
  const EstimatorParams d{};
  EXPECT_EQ(cfg.estimator.gravity, d.gravity);
  EXPECT_EQ(cfg.estimator.nominal_dt_s, d.nominal_dt_s);
  EXPECT_EQ(cfg.estimator.init.sigma_yaw, d.init.sigma_yaw);
  EXPECT_EQ(cfg.estimator.leg_odometry.min_stance_legs, d.leg_odometry.min_stance_legs);
}

}  // namespace
}  // namespace legato::config
